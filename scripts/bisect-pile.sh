#!/usr/bin/env bash
# For `git bisect run` started with --no-checkout (the work tree stays as it is): exports
# BISECT_HEAD to $BISECT_DIR (default /tmp/guidesim-bisect), builds guidesim there, runs the
# benchmark pile of N boxes (scripts/make-pile.py, default 2000) and calls the commit good when
# every box is slower than 1 m/s at 2 s (scripts/stack-metrics.py). Each commit's figures are
# appended to $BISECT_DIR/log.txt. Issue 23:
#   git bisect start --no-checkout HEAD 1f435dc && git bisect run scripts/bisect-pile.sh
set -uo pipefail
here=$(cd "$(dirname "$0")" && pwd)
N=${N:-2000}
dir=${BISECT_DIR:-/tmp/guidesim-bisect}
c=$(git rev-parse BISECT_HEAD)
mkdir -p "$dir"
cp "$here/make-pile.py" "$here/stack-metrics.py" "$dir/" 2>/dev/null || true
scene=$(python3 "$dir/make-pile.py" "$N" "$dir/pile_$N.yaml")
rm -rf "$dir/src"; mkdir -p "$dir/src"; git archive "$c" | tar -x -C "$dir/src"
(cd "$dir/src" && CCACHE_BASEDIR="$dir" cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release \
   -DCMAKE_CXX_COMPILER_LAUNCHER=ccache >/dev/null &&
 CCACHE_BASEDIR="$dir" cmake --build build -j 2 --target guidesim >"$dir/build.log" 2>&1) || exit 125
"$dir/src/build/app/guidesim" simulate "$scene" --csv "$dir/pile.csv" -q --stats >"$dir/stats.txt" 2>&1 || exit 125
m=$(python3 "$dir/stack-metrics.py" "$dir/pile.csv" 0.5 --at 2)
echo "$(git log -1 --format='%h %s' "$c" | cut -c1-80) :: $m :: $(tail -n 1 "$dir/stats.txt")" >>"$dir/log.txt"
s=$(sed -E 's/.*speed_at=([0-9.]+).*/\1/' <<<"$m")
awk -v s="$s" 'BEGIN { exit !(s < 1.0) }'
