#!/usr/bin/env bash
# The bird's Figure 3 (the paper, section 5.1): simulates the four variations under
# scenes/bird/ (calm, one ball, three balls, a heavy ball), renders the calm scene's first frame
# (no overlays) as the background, and draws the bird body's trajectory of each variation over
# it with scripts/compose-trails.py, projected with the scene's camera, one colour each, with a
# legend. Prints each variation's arrival time and peak distance to the path.
#   scripts/bird-variations.sh [OUT]      default: out/bird_variations.png
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD_DIR=${BUILD_DIR:-build}
OUT=${1:-out/bird_variations.png}
cmake --build "$BUILD_DIR" --target guidesim >/dev/null
BIN="$BUILD_DIR/app/guidesim"
WORK=out/bird_variations
mkdir -p "$WORK" "$(dirname "$OUT")"

for v in calm one_ball balls heavy_ball; do
  "$BIN" simulate "scenes/bird/$v.yaml" --csv "$WORK/$v.csv" >/dev/null
done
"$BIN" render scenes/bird/calm.yaml -o "$WORK/background" --frames 0:0 --overlay none >/dev/null

python3 scripts/compose-trails.py --scene scenes/bird/calm.yaml \
  --background "$WORK/background/frame_00000.png" --out "$OUT" \
  --trail "$WORK/calm.csv" "#ffd21f" "calm" \
  --trail "$WORK/one_ball.csv" "#ff5a36" "one ball (0.5 kg)" \
  --trail "$WORK/balls.csv" "#2fd3ff" "three balls (0.5 kg)" \
  --trail "$WORK/heavy_ball.csv" "#c040ff" "heavy ball (3 kg)"

# Arrival: the first time the target is at the last key and the body within 0.1 m of it.
python3 - "$WORK" <<'PY'
import csv, math, sys
print("%-12s %10s %16s" % ("variation", "arrival_s", "peak_path_dist_m"))
for v in ("calm", "one_ball", "balls", "heavy_ball"):
    rows = [r for r in csv.DictReader(open("%s/%s.csv" % (sys.argv[1], v))) if r["body"] == "body"]
    last_u = max(float(r["target_u"]) for r in rows)
    end = (7.5, 2.7, 0.6)
    arrival = next((float(r["time"]) for r in rows if float(r["target_u"]) >= last_u - 1e-9 and
                    math.dist([float(r[k]) for k in ("px", "py", "pz")], end) < 0.1), float("nan"))
    peak = max(float(r["path_dist"]) for r in rows)
    print("%-12s %10.2f %16.3f" % (v, arrival, peak))
PY
echo "wrote $OUT"
