#!/usr/bin/env python3
"""The bird's wing beats against the body's progress, as an SVG chart (docs/images/wing_beats.svg).

Usage: scripts/wing-beats.py SYNCED.csv OWN.csv OUT.svg
The CSVs are `guidesim simulate --csv` telemetry of scenes/bird/synced.yaml (the wings in the
body's sync group) and scenes/bird/balls.yaml (the wings on their own pace), both with the
three balls. x: the body's translation target parameter (key units of the flight path); y: the
right wing's beats, its rotation target parameter over its 2 loop keys. In the group the curve
keeps to 2 beats per key interval (within the 0.1 key tolerance); alone it does not.
"""
import csv
import sys


def series(path):
    pts = []
    rows = {}
    for r in csv.DictReader(open(path)):
        rows.setdefault(r['time'], {})[r['body']] = r
    for t in sorted(rows, key=float):
        d = rows[t]
        pts.append((float(d['body']['target_u']), float(d['right_wing']['target_ru']) / 2))
    return pts


def main():
    synced, own, out = sys.argv[1:4]
    W, H, L, B, R, T = 720, 420, 60, 50, 20, 20
    xmax, ymax = 5.0, 15.0
    X = lambda u: L + (W - L - R) * u / xmax
    Y = lambda b: H - B - (H - B - T) * b / ymax
    svg = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{W}" height="{H}" '
           f'font-family="sans-serif" font-size="13">',
           f'<rect width="{W}" height="{H}" fill="white"/>']
    for k in range(6):  # key lines and beat grid
        svg.append(f'<line x1="{X(k):.1f}" y1="{T}" x2="{X(k):.1f}" y2="{H - B}" stroke="#ddd"/>')
        svg.append(f'<text x="{X(k):.1f}" y="{H - B + 18}" text-anchor="middle">{k}</text>')
    for b in range(0, 16, 2):
        svg.append(f'<line x1="{L}" y1="{Y(b):.1f}" x2="{W - R}" y2="{Y(b):.1f}" stroke="#eee"/>')
        svg.append(f'<text x="{L - 8}" y="{Y(b) + 4:.1f}" text-anchor="end">{b}</text>')
    svg.append(f'<text x="{(L + W - R) / 2}" y="{H - 10}" text-anchor="middle">'
               'body target (key of the flight path)</text>')
    svg.append(f'<text x="16" y="{(T + H - B) / 2}" text-anchor="middle" '
               f'transform="rotate(-90 16 {(T + H - B) / 2})">wing beats</text>')
    svg.append(f'<line x1="{X(0)}" y1="{Y(0)}" x2="{X(5)}" y2="{Y(10)}" stroke="#888" '
               'stroke-dasharray="4 4"/>')
    for path, colour, label, ly in ((own, '#c0392b', 'wings on their own pace (balls.yaml)', 40),
                                    (synced, '#2f6fb0', 'wings in the body\'s group, beats: 2 (synced.yaml)', 60)):
        pts = series(path)
        d = ' '.join(f'{X(u):.1f},{Y(b):.1f}' for u, b in pts if u <= xmax and b <= ymax)
        svg.append(f'<polyline points="{d}" fill="none" stroke="{colour}" stroke-width="2"/>')
        svg.append(f'<line x1="{L + 20}" y1="{ly}" x2="{L + 50}" y2="{ly}" stroke="{colour}" stroke-width="2"/>')
        svg.append(f'<text x="{L + 58}" y="{ly + 4}">{label}</text>')
    svg.append(f'<text x="{L + 58}" y="84" fill="#666">dashed: 2 beats per key interval</text>')
    svg.append('</svg>')
    open(out, 'w').write('\n'.join(svg) + '\n')


if __name__ == '__main__':
    main()
