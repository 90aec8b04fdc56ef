#!/usr/bin/env bash
# The image regression set: every shipped scene under scenes/, rendered small (160x90, no
# multisampling) at three frames each (the first, the middle and the last: the simulation
# runs from t = 0 to each), diffed with `guidesim diff` against the references committed in
# tests/golden/scenes/. Writes a report to $OUT/report.txt (default build/regress) and fails
# if any frame is off. Runs in the CTest suite.
#   scripts/regress.sh            check
#   scripts/regress.sh --update   re-render the references on purpose (then review and commit)
set -uo pipefail
cd "$(dirname "$0")/.."
UPDATE=0
[ "${1:-}" = "--update" ] && UPDATE=1
BUILD_DIR=${BUILD_DIR:-build}
BIN=${GUIDESIM:-$BUILD_DIR/app/guidesim}
if [ -z "${GUIDESIM:-}" ]; then
  cmake --build "$BUILD_DIR" --target guidesim >/dev/null || { echo "regress: build failed" >&2; exit 1; }
fi
OUT=${OUT:-$BUILD_DIR/regress}
GOLDEN=tests/golden/scenes
# Tolerances: llvmpipe is deterministic on one machine kind; the margin absorbs a different
# CPU's rounding in the rasteriser without hiding a real change.
TOL=(--max-diff 16 --max-fraction 0.002)
rm -rf "$OUT/frames" && mkdir -p "$OUT/frames"
report="$OUT/report.txt"
: >"$report"
status=0
while IFS= read -r scene; do
  name=${scene#scenes/}; name=${name%.yaml}; name=${name//\//_}
  count=$("$BIN" check "$scene" | sed -nE 's/^frames: ([0-9]+) .*/\1/p')
  [ -n "$count" ] || { echo "FAILED  $scene: guidesim check failed" | tee -a "$report"; status=1; continue; }
  dest="$OUT/frames/$name"
  for f in 0 $(( (count - 1) / 2 )) $(( count - 1 )); do
    "$BIN" render "$scene" -o "$dest" --frames "$f:$f" --width 160 --height 90 --samples 1 -q --force \
      >>"$OUT/render.log" 2>&1 || { echo "FAILED  $scene: render of frame $f failed" | tee -a "$report"; status=1; }
  done
  rm -f "$dest/manifest.json"
  if [ $UPDATE -eq 1 ]; then
    rm -rf "${GOLDEN:?}/$name" && mkdir -p "$GOLDEN/$name" && cp "$dest"/frame_*.png "$GOLDEN/$name/"
    echo "updated $GOLDEN/$name" | tee -a "$report"
    continue
  fi
  if "$BIN" diff "$GOLDEN/$name" "$dest" "${TOL[@]}" --out "$OUT/heatmaps/$name" >>"$report" 2>&1; then
    echo "ok      $scene"
  else
    echo "FAILED  $scene (see $report, heat maps in $OUT/heatmaps/$name)"
    status=1
  fi
done < <(find scenes -name '*.yaml' | sort)
[ $UPDATE -eq 1 ] && { echo "regress: references updated in $GOLDEN; review and commit them"; exit 0; }
if [ $status -eq 0 ]; then echo "regress: all scenes match tests/golden/scenes"; else echo "regress: FAILED (report: $report)"; fi
exit $status
