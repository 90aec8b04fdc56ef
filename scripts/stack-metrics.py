#!/usr/bin/env python3
"""Measures how a stack or pile of cubes settled, from `guidesim simulate --csv`:
    scripts/stack-metrics.py TELEMETRY.csv SIZE [--at T] [--contacts CONTACTS.csv]
SIZE is the cubes' side (m). Prints, over the dynamic bodies:
  drift_m      largest horizontal distance of a centre from where it started (at the end)
  sink_m       largest drop of a centre below where it started (at the end)
  max_tilt_deg largest tilt (angle of the cube's nearest axis from vertical), over all rows
  speed_at     largest speed at time T (default: the last row), m/s
  lowest_m     lowest corner over all rows (m, < 0 is below the ground)
  floor_ratio  (with --contacts) the floor's normal force over N m g at the last row
"""
import argparse
import csv
import math


def main():
    p = argparse.ArgumentParser()
    p.add_argument("csv")
    p.add_argument("size", type=float)
    p.add_argument("--at", type=float)
    p.add_argument("--contacts")
    p.add_argument("--mass", type=float, default=1.0)
    a = p.parse_args()
    half = a.size / 2
    start, last = {}, {}
    tilt = 0.0
    lowest = float("inf")
    speed_at = 0.0
    t_last = 0.0
    at_rows = {}
    for r in csv.DictReader(open(a.csv)):
        if r["body"] == "floor":
            continue
        b = r["body"]
        start.setdefault(b, r)
        last[b] = r
        t = float(r["time"])
        t_last = max(t_last, t)
        w, x, y, z = (float(r[k]) for k in ("qw", "qx", "qy", "qz"))
        # world y of the body's axes: the second row of R
        ry = (2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x))
        up = max(abs(c) for c in ry)
        tilt = max(tilt, math.degrees(math.acos(min(1.0, up))))
        py = float(r["py"])
        lowest = min(lowest, py - half * (abs(ry[0]) + abs(ry[1]) + abs(ry[2])))
        if a.at is not None and abs(t - a.at) < 1e-9:
            at_rows[b] = r
    rows_at = at_rows if a.at is not None else last
    for r in rows_at.values():
        speed_at = max(speed_at, math.sqrt(sum(float(r[k]) ** 2 for k in ("vx", "vy", "vz"))))
    drift = max(math.hypot(float(last[b]["px"]) - float(start[b]["px"]),
                           float(last[b]["pz"]) - float(start[b]["pz"])) for b in last)
    sink = max(float(start[b]["py"]) - float(last[b]["py"]) for b in last)
    out = "bodies=%d t=%g drift_m=%.5f sink_m=%.5f max_tilt_deg=%.3f speed_at=%.4f lowest_m=%.5f" % (
        len(last), t_last, drift, sink, tilt, speed_at, lowest)
    if a.contacts:
        fn, t_c = 0.0, None
        rows = list(csv.DictReader(open(a.contacts)))
        t_c = max(float(r["time"]) for r in rows)
        for r in rows:
            if float(r["time"]) == t_c and "floor" in (r["body_a"], r["body_b"]):
                fn += float(r["fn"])
        out += " floor_ratio=%.4f" % (fn / (len(last) * a.mass * 9.81))
    print(out)


if __name__ == "__main__":
    main()
