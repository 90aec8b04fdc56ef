#!/usr/bin/env bash
# The image regression set: every shipped scene under scenes/, rendered small (160x90, no
# multisampling) at three frames each (the first, the middle and the last: the simulation
# runs from t = 0 to each), diffed with `guidesim diff` against the references committed in
# tests/golden/scenes/. Writes a report to $OUT/report.txt (default build/regress) and fails
# if any frame is off. Runs in the CTest suite.
#   scripts/regress.sh            check
#   scripts/regress.sh --update   re-render the references on purpose (then review and commit)
#   REGRESS_FRAMES=last scripts/regress.sh   only the last frame of each scene: every scene
#                                 simulated once, whole (the sanitized stage of scripts/test.sh:
#                                 there each render costs 10-20 times more; the Release stage
#                                 checks all three)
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
  frames=(0 $(( (count - 1) / 2 )) $(( count - 1 )))
  [ "${REGRESS_FRAMES:-all}" = last ] && frames=($(( count - 1 )))
  for f in "${frames[@]}"; do
    "$BIN" render "$scene" -o "$dest" --frames "$f:$f" --width 160 --height 90 --samples 1 -q --force \
      >>"$OUT/render.log" 2>&1 || { echo "FAILED  $scene: render of frame $f failed" | tee -a "$report"; status=1; }
  done
  rm -f "$dest/manifest.json"
  if [ $UPDATE -eq 1 ]; then
    rm -rf "${GOLDEN:?}/$name" && mkdir -p "$GOLDEN/$name" && cp "$dest"/frame_*.png "$GOLDEN/$name/"
    echo "updated $GOLDEN/$name" | tee -a "$report"
    continue
  fi
  ref="$GOLDEN/$name" new="$dest"
  if [ "${REGRESS_FRAMES:-all}" = last ]; then
    png=$(printf 'frame_%05d.png' $(( count - 1 )))
    ref="$GOLDEN/$name/$png" new="$dest/$png"
  fi
  if "$BIN" diff "$ref" "$new" "${TOL[@]}" --out "$OUT/heatmaps/$name" >>"$report" 2>&1; then
    echo "ok      $scene"
  else
    echo "FAILED  $scene (see $report, heat maps in $OUT/heatmaps/$name)"
    status=1
  fi
done < <(find scenes -name '*.yaml' | sort)
[ $UPDATE -eq 1 ] && { echo "regress: references updated in $GOLDEN; review and commit them"; exit 0; }
if [ $status -eq 0 ]; then echo "regress: all scenes match tests/golden/scenes"; else echo "regress: FAILED (report: $report)"; fi
exit $status
