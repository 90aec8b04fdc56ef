#!/usr/bin/env bash
# Renders every scene under scenes/ (or the ones named) into out/NAME, N at a time, with a log
# per scene in out/logs/NAME.log; prints a summary and fails if any scene fails.
# OUT_ROOT=DIR puts the folders under DIR instead of out/.
#   scripts/render-all.sh [-j N] [SCENE.yaml ...] [-- extra guidesim render options]
set -uo pipefail
cd "$(dirname "$0")/.."
JOBS=1
SCENES=()
EXTRA=()
while [ $# -gt 0 ]; do
  case "$1" in
    -j) JOBS=${2:?-j needs a number}; shift 2 ;;
    -j*) JOBS=${1#-j}; shift ;;
    --) shift; EXTRA=("$@"); break ;;
    -h|--help) sed -n '2,4p' "$0"; exit 0 ;;
    *) SCENES+=("$1"); shift ;;
  esac
done
[[ "$JOBS" =~ ^[1-9][0-9]*$ ]] || { echo "render-all: -j wants a positive number, got '$JOBS'" >&2; exit 2; }
BUILD_DIR=${BUILD_DIR:-build}
BIN=${GUIDESIM:-$BUILD_DIR/app/guidesim}
if [ -z "${GUIDESIM:-}" ]; then
  cmake -S . -B "$BUILD_DIR" -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null && \
    cmake --build "$BUILD_DIR" --target guidesim >/dev/null || { echo "render-all: build failed" >&2; exit 1; }
fi
if [ ${#SCENES[@]} -eq 0 ]; then
  mapfile -t SCENES < <(find scenes -name '*.yaml' | sort)
fi
OUT_ROOT=${OUT_ROOT:-out}
mkdir -p "$OUT_ROOT/logs"
export BIN OUT_ROOT
render_one() {
  local scene=$1; shift
  local name; name=$(basename "$scene" .yaml)
  [ "$(dirname "$scene")" != "scenes" ] && name="$(basename "$(dirname "$scene")")_$name"
  if "$BIN" render "$scene" -o "$OUT_ROOT/$name" -q "$@" >"$OUT_ROOT/logs/$name.log" 2>&1; then
    echo "ok      $scene -> $OUT_ROOT/$name"
  else
    echo "FAILED  $scene ($OUT_ROOT/logs/$name.log)"
  fi
}
export -f render_one
start=$(date +%s)
results=$(printf '%s\n' "${SCENES[@]}" | xargs -P "$JOBS" -I{} bash -c 'render_one "$@"' _ {} "${EXTRA[@]}")
echo "$results"
failed=$(grep -c '^FAILED' <<<"$results" || true)
total=${#SCENES[@]}
echo "render-all: $((total - failed))/$total scenes rendered, $failed failed, in $(( $(date +%s) - start )) s"
[ "$failed" -eq 0 ]
