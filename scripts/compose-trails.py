#!/usr/bin/env python3
"""Draws bodies' trails from guidesim telemetry over a rendered frame (the bird's Figure 3).

    scripts/compose-trails.py --scene SCENE --background PNG --out PNG \\
        [--body NAME] [--balls PREFIX] --trail CSV COLOUR LABEL [--trail ...]

Each --trail is one variation: the CSV of `guidesim simulate --csv`, a colour "#rrggbb" and a
label for the legend. The trail of body NAME (default `body`) is drawn as a thick line with a
dot every 0.5 s of simulated time (so the dots show when it got where); bodies whose name
starts with PREFIX (default `ball`) are drawn as thin lines in the same colour up to a ring
where they came closest to the bird (the impact), then fainter for 0.3 s. The first --trail is
drawn last, on top. The points are projected with
the camera of SCENE (its `camera:` map, written on one line as a YAML flow map with
`position`, `look_at`, optional `up` and `fov`; `follow` is not supported), with the same
maths as guidesim's renderer (a look-at view, a perspective of vertical field of view `fov` and
the background's aspect). A legend in the top-left corner shows each colour and label (a
built-in 5x7 bitmap font; labels are drawn in capitals).

Python 3 standard library only (zlib and struct read and write the PNGs: 8-bit RGB or RGBA,
not interlaced).
"""
import argparse
import csv
import math
import re
import struct
import sys
import zlib


# ---- PNG ------------------------------------------------------------------------------


def read_png(path):
    data = open(path, "rb").read()
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        sys.exit("%s: not a PNG file" % path)
    pos, idat, w = 8, b"", None
    while pos < len(data):
        n, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + n]
        pos += 12 + n
        if kind == b"IHDR":
            w, h, depth, ctype, _, _, interlace = struct.unpack(">IIBBBBB", body)
            if depth != 8 or ctype not in (2, 6) or interlace:
                sys.exit("%s: only 8-bit RGB/RGBA non-interlaced PNGs are read" % path)
            bpp = 3 if ctype == 2 else 4
        elif kind == b"IDAT":
            idat += body
        elif kind == b"IEND":
            break
    raw = zlib.decompress(idat)
    stride = w * bpp
    rows, prev = [], bytearray(stride)
    for y in range(h):
        f = raw[y * (stride + 1)]
        line = bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for i in range(stride):
            a = line[i - bpp] if i >= bpp else 0
            b = prev[i]
            c = prev[i - bpp] if i >= bpp else 0
            if f == 1:
                line[i] = (line[i] + a) & 255
            elif f == 2:
                line[i] = (line[i] + b) & 255
            elif f == 3:
                line[i] = (line[i] + (a + b) // 2) & 255
            elif f == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[i] = (line[i] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        prev = line
        rows.append(line)
    img = Image(w, h)
    for y, line in enumerate(rows):
        for x in range(w):
            img.px[y * w + x] = (line[x * bpp], line[x * bpp + 1], line[x * bpp + 2])
    return img


def write_png(path, img):
    raw = bytearray()
    for y in range(img.h):
        raw.append(0)
        for x in range(img.w):
            raw.extend(bytes(int(round(max(0, min(255, c)))) for c in img.px[y * img.w + x]))

    def chunk(kind, body):
        return (struct.pack(">I", len(body)) + kind + body +
                struct.pack(">I", zlib.crc32(kind + body) & 0xFFFFFFFF))

    out = b"\x89PNG\r\n\x1a\n"
    out += chunk(b"IHDR", struct.pack(">IIBBBBB", img.w, img.h, 8, 2, 0, 0, 0))
    out += chunk(b"IDAT", zlib.compress(bytes(raw), 9))
    out += chunk(b"IEND", b"")
    with open(path, "wb") as f:
        f.write(out)


class Image:
    def __init__(self, w, h):
        self.w, self.h = w, h
        self.px = [(0, 0, 0)] * (w * h)

    def blend(self, x, y, rgb, a):
        if 0 <= x < self.w and 0 <= y < self.h and a > 0:
            a = min(1.0, a)
            o = self.px[y * self.w + x]
            self.px[y * self.w + x] = tuple(o[i] * (1 - a) + rgb[i] * a for i in range(3))

    def disc(self, cx, cy, r, rgb, alpha=1.0):
        """An anti-aliased filled disc (coverage from the distance to the rim)."""
        for y in range(int(cy - r - 1), int(cy + r + 2)):
            for x in range(int(cx - r - 1), int(cx + r + 2)):
                d = math.hypot(x + 0.5 - cx, y + 0.5 - cy)
                self.blend(x, y, rgb, alpha * max(0.0, min(1.0, r + 0.5 - d)))

    def ring(self, cx, cy, r, width, rgb):
        for y in range(int(cy - r - width), int(cy + r + width + 1)):
            for x in range(int(cx - r - width), int(cx + r + width + 1)):
                d = abs(math.hypot(x + 0.5 - cx, y + 0.5 - cy) - r)
                self.blend(x, y, rgb, max(0.0, min(1.0, width / 2 + 0.5 - d)))

    def polyline(self, pts, width, rgb, alpha=1.0):
        """An anti-aliased thick polyline: each pixel takes the coverage of its distance to the
        nearest segment (so the joins are round and nothing is drawn twice)."""
        if len(pts) < 2:
            return
        r = width / 2
        cov = {}
        for (x0, y0), (x1, y1) in zip(pts, pts[1:]):
            dx, dy = x1 - x0, y1 - y0
            ll = dx * dx + dy * dy
            for y in range(int(min(y0, y1) - r - 1), int(max(y0, y1) + r + 2)):
                if not 0 <= y < self.h:
                    continue
                for x in range(int(min(x0, x1) - r - 1), int(max(x0, x1) + r + 2)):
                    if not 0 <= x < self.w:
                        continue
                    px, py = x + 0.5, y + 0.5
                    t = 0.0 if ll == 0 else max(0.0, min(1.0, ((px - x0) * dx + (py - y0) * dy) / ll))
                    d = math.hypot(px - x0 - t * dx, py - y0 - t * dy)
                    c = max(0.0, min(1.0, r + 0.5 - d))
                    if c > cov.get((x, y), 0.0):
                        cov[(x, y)] = c
        for (x, y), c in cov.items():
            self.blend(x, y, rgb, alpha * c)

    def rect(self, x0, y0, x1, y1, rgb, alpha=1.0):
        for y in range(max(0, y0), min(self.h, y1)):
            for x in range(max(0, x0), min(self.w, x1)):
                self.blend(x, y, rgb, alpha)


# ---- a 5x7 bitmap font (capitals, digits, a little punctuation) ---------------------------

FONT = {
    "A": "01110 10001 10001 11111 10001 10001 10001", "B": "11110 10001 10001 11110 10001 10001 11110",
    "C": "01110 10001 10000 10000 10000 10001 01110", "D": "11110 10001 10001 10001 10001 10001 11110",
    "E": "11111 10000 10000 11110 10000 10000 11111", "F": "11111 10000 10000 11110 10000 10000 10000",
    "G": "01110 10001 10000 10111 10001 10001 01111", "H": "10001 10001 10001 11111 10001 10001 10001",
    "I": "01110 00100 00100 00100 00100 00100 01110", "J": "00111 00010 00010 00010 00010 10010 01100",
    "K": "10001 10010 10100 11000 10100 10010 10001", "L": "10000 10000 10000 10000 10000 10000 11111",
    "M": "10001 11011 10101 10101 10001 10001 10001", "N": "10001 10001 11001 10101 10011 10001 10001",
    "O": "01110 10001 10001 10001 10001 10001 01110", "P": "11110 10001 10001 11110 10000 10000 10000",
    "Q": "01110 10001 10001 10001 10101 10010 01101", "R": "11110 10001 10001 11110 10100 10010 10001",
    "S": "01111 10000 10000 01110 00001 00001 11110", "T": "11111 00100 00100 00100 00100 00100 00100",
    "U": "10001 10001 10001 10001 10001 10001 01110", "V": "10001 10001 10001 10001 10001 01010 00100",
    "W": "10001 10001 10001 10101 10101 10101 01010", "X": "10001 10001 01010 00100 01010 10001 10001",
    "Y": "10001 10001 01010 00100 00100 00100 00100", "Z": "11111 00001 00010 00100 01000 10000 11111",
    "0": "01110 10001 10011 10101 11001 10001 01110", "1": "00100 01100 00100 00100 00100 00100 01110",
    "2": "01110 10001 00001 00010 00100 01000 11111", "3": "11111 00010 00100 00010 00001 10001 01110",
    "4": "00010 00110 01010 10010 11111 00010 00010", "5": "11111 10000 11110 00001 00001 10001 01110",
    "6": "00110 01000 10000 11110 10001 10001 01110", "7": "11111 00001 00010 00100 01000 01000 01000",
    "8": "01110 10001 10001 01110 10001 10001 01110", "9": "01110 10001 10001 01111 00001 00010 01100",
    " ": "00000 00000 00000 00000 00000 00000 00000", ".": "00000 00000 00000 00000 00000 01100 01100",
    ",": "00000 00000 00000 00000 01100 00100 01000", "-": "00000 00000 00000 11111 00000 00000 00000",
    "(": "00010 00100 01000 01000 01000 00100 00010", ")": "01000 00100 00010 00010 00010 00100 01000",
    "/": "00001 00010 00010 00100 01000 01000 10000", ":": "00000 01100 01100 00000 01100 01100 00000",
    "=": "00000 00000 11111 00000 11111 00000 00000", "+": "00000 00100 00100 11111 00100 00100 00000",
}


def text(img, x, y, s, scale, rgb):
    """Draws s with its top-left corner at (x, y); returns the width drawn (pixels)."""
    cx = x
    for ch in s.upper():
        rows = FONT.get(ch, FONT[" "]).split()
        for j, row in enumerate(rows):
            for i, bit in enumerate(row):
                if bit == "1":
                    img.rect(cx + i * scale, y + j * scale, cx + (i + 1) * scale,
                             y + (j + 1) * scale, rgb)
        cx += 6 * scale
    return cx - x


# ---- the camera ---------------------------------------------------------------------------


def parse_vec(s):
    return [float(t) for t in s.split(",")]


def scene_camera(path):
    """position, look_at, up, fov of the scene's one-line `camera: {...}` flow map."""
    src = open(path).read()
    m = re.search(r"^camera:\s*\{(.*)\}\s*(#.*)?$", src, re.M)
    if not m:
        sys.exit("%s: no one-line `camera: {...}` map found" % path)
    body = m.group(1)
    if "follow" in body:
        sys.exit("%s: camera.follow is not supported here" % path)
    cam = {"position": [0, 3, 12], "look_at": [0, 0, 0], "up": [0, 1, 0], "fov": 45.0}
    for key in ("position", "look_at", "up"):
        v = re.search(key + r"\s*:\s*\[([^\]]*)\]", body)
        if v:
            cam[key] = parse_vec(v.group(1))
    f = re.search(r"fov\s*:\s*([-+0-9.eE]+)", body)
    if f:
        cam["fov"] = float(f.group(1))
    return cam


def sub(a, b):
    return [a[i] - b[i] for i in range(3)]


def dot(a, b):
    return sum(a[i] * b[i] for i in range(3))


def cross(a, b):
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]


def norm(a):
    n = math.sqrt(dot(a, a))
    return [x / n for x in a]


def projector(cam, w, h):
    """World point -> pixel (x right, y down), as guidesim's LookAt and Perspective do."""
    eye = cam["position"]
    fwd = norm(sub(cam["look_at"], eye))
    right = norm(cross(fwd, cam["up"]))
    up = cross(right, fwd)
    f = 1.0 / math.tan(math.radians(cam["fov"]) / 2)
    aspect = w / h

    def project(p):
        d = sub(p, eye)
        xc, yc, zc = dot(d, right), dot(d, up), -dot(d, fwd)
        if zc >= -1e-6:
            return None                      # behind the camera
        xn, yn = f / aspect * xc / -zc, f * yc / -zc
        return ((xn + 1) / 2 * w, (1 - yn) / 2 * h)

    return project


# ---- main ---------------------------------------------------------------------------------


def hex_colour(s):
    s = s.lstrip("#")
    return tuple(int(s[i:i + 2], 16) for i in (0, 2, 4))


def load_trails(path, body, balls):
    """{name: [(time, (x, y, z)), ...]} of the bird body and the balls of one CSV."""
    out = {}
    with open(path) as f:
        for r in csv.DictReader(f):
            name = r["body"]
            if name == body or name.startswith(balls):
                out.setdefault(name, []).append(
                    (float(r["time"]), (float(r["px"]), float(r["py"]), float(r["pz"]))))
    if body not in out:
        sys.exit("%s: no rows for body '%s'" % (path, body))
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scene", required=True)
    ap.add_argument("--background", required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--body", default="body")
    ap.add_argument("--balls", default="ball")
    ap.add_argument("--title", default="")
    ap.add_argument("--trail", nargs=3, action="append", required=True,
                    metavar=("CSV", "COLOUR", "LABEL"))
    a = ap.parse_args()

    img = read_png(a.background)
    project = projector(scene_camera(a.scene), img.w, img.h)
    s = max(1.0, img.h / 360.0)              # line widths scale with the picture
    # the first trail is drawn last, on top (it is the reference, e.g. the calm flight)
    for path, colour, _ in reversed(a.trail):
        rgb = hex_colour(colour)
        trails = load_trails(path, a.body, a.balls)
        bird = trails[a.body]
        where = dict(bird)
        for name, pts in trails.items():
            if name == a.body:
                continue
            # the ball up to the moment it came nearest to the bird (its impact), then its
            # next 0.3 s, fainter
            near = min(pts, key=lambda tp: math.dist(tp[1], where.get(tp[0], bird[-1][1])))
            before = [project(p) for t, p in pts if t <= near[0]]
            after = [project(p) for t, p in pts if near[0] <= t <= near[0] + 0.3]
            img.polyline([q for q in before if q], 1.6 * s, rgb, 0.9)
            img.polyline([q for q in after if q], 1.2 * s, rgb, 0.4)
            q = project(near[1])
            if q:
                img.ring(q[0], q[1], 4.5 * s, 1.4 * s, rgb)
        # a dark halo under the bird's line keeps it readable over sky and grass alike
        line = [q for q in (project(p) for _, p in bird) if q]
        img.polyline(line, 4.2 * s, (20, 20, 20), 0.35)
        img.polyline(line, 2.6 * s, rgb)
        for t, p in bird:
            if abs(t * 2 - round(t * 2)) < 1e-6:   # every 0.5 s
                q = project(p)
                if q:
                    img.disc(q[0], q[1], 3.0 * s, (20, 20, 20), 0.6)
                    img.disc(q[0], q[1], 2.2 * s, rgb)

    # legend: a translucent panel, one swatch and label per variation
    fs = max(1, int(round(2 * s)))            # font scale
    row = 9 * fs + 4
    pad = int(6 * s)
    width = max(len(l) for _, _, l in a.trail) * 6 * fs + 24 * fs + 2 * pad
    rows = len(a.trail) + (1 if a.title else 0)
    img.rect(pad, pad, pad + width, pad + rows * row + pad, (255, 255, 255), 0.75)
    y = 2 * pad
    if a.title:
        text(img, 2 * pad, y, a.title, fs, (30, 30, 30))
        y += row
    for _, colour, label in a.trail:
        rgb = hex_colour(colour)
        img.polyline([(2 * pad, y + 3.5 * fs), (2 * pad + 14 * fs, y + 3.5 * fs)], 2.6 * s, rgb)
        img.disc(2 * pad + 7 * fs, y + 3.5 * fs, 2.2 * s, rgb)
        text(img, 2 * pad + 18 * fs, y, label, fs, (30, 30, 30))
        y += row
    write_png(a.out, img)


if __name__ == "__main__":
    main()
