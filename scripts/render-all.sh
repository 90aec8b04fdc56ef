#!/usr/bin/env bash
# Renders scenes into OUT/NAME, N at a time, with a log per scene in OUT/logs/NAME.log; prints
# a line per scene and a summary, and fails if any scene fails.
#   scripts/render-all.sh [-j N] [-o OUT] [--build] [SCENE.yaml ...] [--batch FILE ...]
#                         [-- extra render options]
# SCENE and OUT are relative to where it is run; OUT defaults to $OUT_ROOT, else ./out. With no
# SCENE and no --batch, every scene under the repository's scenes/. A batch file lists scenes
# with their own render options (format: scripts/batch.sh; example: scenes/batches/small.batch);
# the extra options after -- apply to every scene, and replace a batch file's option of the
# same name. NAME is the file's name without .yaml, prefixed with its folder's name
# ("bird_calm") unless the folder is called scenes.
# The guidesim used (said on the first line): $GUIDESIM, else guidesim on PATH, else the
# repository's build/app/guidesim. Nothing is built unless --build (cmake, into $BUILD_DIR,
# default the repository's build/; its output in OUT/logs/build.log). Nothing is written
# outside OUT (and that build folder). Exit status: 0 all rendered, 1 a scene failed, 2 usage.
set -uo pipefail
REPO=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
JOBS=1
BUILD=0
OUT=${OUT_ROOT:-out}
EXTRA=()
usage() { echo "render-all: $1 (see scripts/render-all.sh --help)" >&2; exit 2; }
# shellcheck source=batch.sh
source "$(dirname "${BASH_SOURCE[0]}")/batch.sh" || { echo "$(basename "$0"): cannot read batch.sh beside it" >&2; exit 1; }
while [ $# -gt 0 ]; do
  case "$1" in
    -j) [ $# -ge 2 ] || usage "-j needs a number"; JOBS=$2; shift 2 ;;
    -j*) JOBS=${1#-j}; shift ;;
    -o) [ $# -ge 2 ] || usage "-o needs a folder"; OUT=$2; shift 2 ;;
    --build) BUILD=1; shift ;;
    --batch) [ $# -ge 2 ] || usage "--batch needs a file"; batch_read "$2"; shift 2 ;;
    --batch=*) batch_read "${1#--batch=}"; shift ;;
    --) shift; EXTRA=("$@"); break ;;
    -h|--help) sed -n '2,15p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; exit 0 ;;
    -*) usage "unknown option '$1'" ;;
    *) batch_add "$1"; shift ;;
  esac
done
[[ "$JOBS" =~ ^[1-9][0-9]*$ ]] || usage "-j wants a positive number, got '$JOBS'"
[ -n "$OUT" ] || usage "-o wants a folder"

# The binary: say which one, never build unasked.
if [ "$BUILD" = 1 ]; then
  BUILD_DIR=${BUILD_DIR:-$REPO/build}
  mkdir -p "$OUT/logs" || exit 1
  echo "render-all: building $BUILD_DIR/app/guidesim (log: $OUT/logs/build.log)"
  if ! { cmake -S "$REPO" -B "$BUILD_DIR" -G Ninja -DCMAKE_BUILD_TYPE=Release &&
         cmake --build "$BUILD_DIR" --target guidesim; } >"$OUT/logs/build.log" 2>&1; then
    echo "render-all: the build failed; the end of $OUT/logs/build.log:" >&2
    tail -n 20 "$OUT/logs/build.log" >&2
    exit 1
  fi
  BIN=$BUILD_DIR/app/guidesim
  echo "render-all: using $BIN (built with --build)"
else
  batch_guidesim render-all "$REPO" ", or pass --build"
fi

if [ ${#BATCH_SCENES[@]} -eq 0 ]; then
  while IFS= read -r scene; do batch_add "$scene"; done < <(find "$REPO/scenes" -name '*.yaml' | LC_ALL=C sort)
fi
SCENES=("${BATCH_SCENES[@]}")
# One output folder per scene: two scenes with the same NAME would share one.
batch_names "$OUT"
NAMES=("${BATCH_NAMES[@]}")
mkdir -p "$OUT/logs" || exit 1
export BIN OUT
# Prints the scene's lines, each prefixed with its index and a tab (for the sort below). Its
# options come joined with the unit separator (one argument, for xargs).
render_one() {
  local k=$1 scene=$2 name=$3 opts=()
  IFS=$'\x1f' read -ra opts <<<"$4"
  local log="$OUT/logs/$name.log" status=0
  "$BIN" render "$scene" -o "$OUT/$name" -q "${opts[@]}" >"$log" 2>&1 || status=$?
  {
    if [ "$status" -eq 0 ]; then
      echo "ok      $scene -> $OUT/$name"
    else
      # The error itself, not only where the log is.
      echo "FAILED  $scene (exit $status; log: $log)"
      grep -m 3 'error' "$log" | sed 's/^/          /'
    fi
  } | sed "s/^/$k\t/"
}
export -f render_one
start=$(date +%s)
# In the scenes' order, whatever order they finish in.
results=$(for k in "${!SCENES[@]}"; do
            batch_options "$k" "${EXTRA[@]}"
            printf '%s\0%s\0%s\0%s\0' "$k" "${SCENES[$k]}" "${NAMES[$k]}" "$(_batch_join "${BATCH_OPTS[@]}")"
          done | xargs -0 -n 4 -P "$JOBS" bash -c 'render_one "$@"' _ 2>&1 |
          LC_ALL=C sort -t "$(printf '\t')" -k1,1n -s | cut -f2-)
echo "$results"
failed=$(grep -c '^FAILED' <<<"$results" || true)
total=${#SCENES[@]}
echo "render-all: $((total - failed))/$total scenes rendered, $failed failed, in $(( $(date +%s) - start )) s"
[ "$failed" -eq 0 ]
