#!/usr/bin/env bash
# The contacts benchmark "pile" (issue: contacts). For each N, generates the scene with
# scripts/make-pile.py, times `guidesim simulate --stats` (no CSV), then reruns with the CSV
# to measure the end state: the lowest box bottom (penetration into the floor) and how many
# boxes ended more than 5 cm from their starting column (x, z); then, by
# scripts/stack-metrics.py, the fastest box at 2 s, the largest tilt and the lowest corner
# over the whole run (issue 23: <= 0.25 m/s, <= 10 deg, above -2 mm at N = 2000 and 4000).
#   scripts/bench-pile.sh [N ...]      default: 100 500 1000 2000
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD_DIR=${BUILD_DIR:-build}
cmake --build "$BUILD_DIR" --target guidesim >/dev/null
BIN="$BUILD_DIR/app/guidesim"
SIZES=("$@")
[ ${#SIZES[@]} -gt 0 ] || SIZES=(100 500 1000 2000)
printf "%6s %14s %14s %12s %10s %10s %10s %12s\n" N ms_per_substep lowest_bottom_m off_column \
  contacts_max speed_2s tilt_deg lowest_ever_m
for n in "${SIZES[@]}"; do
  scene=$(python3 scripts/make-pile.py "$n")
  stats=$("$BIN" simulate "$scene" --stats | tail -n 1)
  ms_step=$(sed -E 's/.*ms_per_step=([0-9.]+).*/\1/' <<<"$stats")
  contacts=$(sed -E 's/.*contacts_max=([0-9]+).*/\1/' <<<"$stats")
  csv="out/bench/pile_$n.csv"
  "$BIN" simulate "$scene" --csv "$csv" >/dev/null
  read -r lowest off < <(python3 - "$csv" "$n" <<'PY'
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
n = int(sys.argv[2])
start, last = {}, {}
for r in rows:
    if r["body"] == "floor":
        continue
    start.setdefault(r["body"], r)
    last[r["body"]] = r
def corners_min_y(r):
    # lowest corner of a 0.5 m cube at pose (p, q)
    w, x, y, z = (float(r[k]) for k in ("qw", "qx", "qy", "qz"))
    py = float(r["py"])
    ys = []
    for sx in (-0.25, 0.25):
        for sy in (-0.25, 0.25):
            for sz in (-0.25, 0.25):
                # y component of R * (sx, sy, sz)
                ry = 2 * (x * y + w * z) * sx + (1 - 2 * (x * x + z * z)) * sy + 2 * (y * z - w * x) * sz
                ys.append(py + ry)
    return min(ys)
lowest = min(corners_min_y(r) for r in last.values())
off = sum(1 for b, r in last.items()
          if ((float(r["px"]) - float(start[b]["px"])) ** 2 +
              (float(r["pz"]) - float(start[b]["pz"])) ** 2) ** 0.5 > 0.05)
print("%.4f %d" % (lowest, off))
PY
)
  m=$(python3 scripts/stack-metrics.py "$csv" 0.5 --at 2)
  speed=$(sed -E 's/.*speed_at=([0-9.]+).*/\1/' <<<"$m")
  tilt=$(sed -E 's/.*max_tilt_deg=([0-9.]+).*/\1/' <<<"$m")
  ever=$(sed -E 's/.*lowest_m=(-?[0-9.]+).*/\1/' <<<"$m")
  printf "%6d %14.4f %14s %12s %10s %10s %10s %12s\n" "$n" "$(awk -v m="$ms_step" 'BEGIN{print m/10}')" \
    "$lowest" "$off" "$contacts" "$speed" "$tilt" "$ever"
done
