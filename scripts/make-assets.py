#!/usr/bin/env python3
"""Writes the small meshes under assets/ (see assets/README.md).

Python 3 standard library only; the output is deterministic (same bytes on every run), so the
generated files are committed and this script only has to be re-run after changing it:

    python3 scripts/make-assets.py            # writes into assets/ next to this script's repo
    python3 scripts/make-assets.py OUT_DIR    # writes somewhere else

Conventions: metres, Y up, triangles counter-clockwise seen from outside (outward normals).
"""
import json
import math
import os
import struct
import sys


def fmt(x):
    """A short, exact-enough decimal for text formats (no '-0')."""
    s = "%.6f" % x
    s = s.rstrip("0").rstrip(".")
    return "0" if s in ("-0", "") else s


def write(path, data):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    mode = "wb" if isinstance(data, bytes) else "w"
    with open(path, mode, **({} if mode == "wb" else {"newline": "\n"})) as f:
        f.write(data)


def sub(a, b):
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2])


def cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def unit(a):
    n = math.sqrt(a[0] ** 2 + a[1] ** 2 + a[2] ** 2)
    return (a[0] / n, a[1] / n, a[2] / n) if n > 0 else (0.0, 0.0, 0.0)


# ---- geometry ---------------------------------------------------------------------------


def box(hx, hy, hz, drop_top=False):
    """An axis-aligned box centred at the origin: 8 vertices, 12 triangles (10 without top)."""
    v = [(sx * hx, sy * hy, sz * hz) for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)]
    # index = 4*ix + 2*iy + iz ; quads listed counter-clockwise from outside
    quads = [
        (0, 1, 3, 2),  # -x
        (4, 6, 7, 5),  # +x
        (0, 4, 5, 1),  # -y
        (2, 3, 7, 6),  # +y (top)
        (0, 2, 6, 4),  # -z
        (1, 5, 7, 3),  # +z
    ]
    if drop_top:
        quads = [q for q in quads if q != (2, 3, 7, 6)]
    f = []
    for a, b, c, d in quads:
        f += [(a, b, c), (a, c, d)]
    return v, f


def icosphere(radius, levels):
    t = (1 + math.sqrt(5)) / 2
    v = [(-1, t, 0), (1, t, 0), (-1, -t, 0), (1, -t, 0), (0, -1, t), (0, 1, t),
         (0, -1, -t), (0, 1, -t), (t, 0, -1), (t, 0, 1), (-t, 0, -1), (-t, 0, 1)]
    v = [unit(p) for p in v]
    f = [(0, 11, 5), (0, 5, 1), (0, 1, 7), (0, 7, 10), (0, 10, 11), (1, 5, 9), (5, 11, 4),
         (11, 10, 2), (10, 7, 6), (7, 1, 8), (3, 9, 4), (3, 4, 2), (3, 2, 6), (3, 6, 8),
         (3, 8, 9), (4, 9, 5), (2, 4, 11), (6, 2, 10), (8, 6, 7), (9, 8, 1)]
    for _ in range(levels):
        cache = {}

        def mid(a, b):
            key = (min(a, b), max(a, b))
            if key not in cache:
                m = tuple((v[a][i] + v[b][i]) / 2 for i in range(3))
                v.append(unit(m))
                cache[key] = len(v) - 1
            return cache[key]

        nf = []
        for a, b, c in f:
            ab, bc, ca = mid(a, b), mid(b, c), mid(c, a)
            nf += [(a, ab, ca), (b, bc, ab), (c, ca, bc), (ab, bc, ca)]
        f = nf
    return [tuple(radius * x for x in p) for p in v], f


def floor_grid(size, cells, amplitude):
    """An open height field over [-size/2, size/2]^2, facing +Y, with gentle bumps."""
    n = cells + 1
    v = []
    for i in range(n):
        for j in range(n):
            x = -size / 2 + size * j / cells
            z = -size / 2 + size * i / cells
            y = amplitude * math.sin(2 * math.pi * x / 5.0) * math.cos(2 * math.pi * z / 4.0)
            y += 0.5 * amplitude * math.sin(2 * math.pi * (x + z) / 7.0)
            v.append((x, y, z))
    f = []
    for i in range(cells):
        for j in range(cells):
            a = i * n + j          # (x_j, z_i)
            b = a + 1              # (x_j+1, z_i)
            c = a + n              # (x_j, z_i+1)
            d = c + 1
            # seen from +Y, going +x then +z is clockwise: (a, c, b) is counter-clockwise
            f += [(a, c, b), (b, c, d)]
    return v, f


def bumpy_track(length, width, cells_x, cells_z):
    """An open height field over [-length/2, length/2] x [-width/2, width/2], facing +Y:
    rounded humps 0.06-0.14 m high across the track, on gentle ripples (the wheel's floor)."""
    humps = [(-4.5, 0.08, 0.5), (-3.2, 0.12, 0.6), (-1.6, 0.06, 0.4), (2.2, 0.14, 0.7),
             (3.6, 0.07, 0.45), (5.0, 0.1, 0.5)]
    nx, nz = cells_x + 1, cells_z + 1
    v = []
    for i in range(nz):
        for j in range(nx):
            x = -length / 2 + length * j / cells_x
            z = -width / 2 + width * i / cells_z
            y = 0.012 * math.sin(2 * math.pi * x / 1.3) * math.cos(2 * math.pi * z / 3.0)
            for c, h, half in humps:
                if abs(x - c) < half:
                    y += h * 0.5 * (1 + math.cos(math.pi * (x - c) / half))
            v.append((x, y, z))
    f = []
    for i in range(cells_z):
        for j in range(cells_x):
            a = i * nx + j
            b = a + 1
            c = a + nx
            d = c + 1
            f += [(a, c, b), (b, c, d)]
    return v, f


def ramp(length, width, slope_deg):
    """A closed wedge: base on y = 0, centred in x and z, rising towards +x."""
    h = length * math.tan(math.radians(slope_deg))
    hl, hw = length / 2, width / 2
    v = [(-hl, 0, -hw), (hl, 0, -hw), (hl, 0, hw), (-hl, 0, hw),  # base
         (hl, h, -hw), (hl, h, hw)]                                # top edge at +x
    f = [(0, 1, 2), (0, 2, 3),        # bottom (faces -y)
         (1, 4, 5), (1, 5, 2),        # back wall at +x
         (0, 3, 5), (0, 5, 4),        # slope
         (0, 4, 1),                   # side at -z
         (3, 2, 5)]                   # side at +z
    return v, f


def torus(major, minor, rings, sides):
    v = []
    for i in range(rings):
        u = 2 * math.pi * i / rings
        for j in range(sides):
            w = 2 * math.pi * j / sides
            r = major + minor * math.cos(w)
            v.append((r * math.cos(u), minor * math.sin(w), -r * math.sin(u)))
    f = []
    for i in range(rings):
        for j in range(sides):
            a = i * sides + j
            b = ((i + 1) % rings) * sides + j
            c = ((i + 1) % rings) * sides + (j + 1) % sides
            d = i * sides + (j + 1) % sides
            f += [(a, b, c), (a, c, d)]
    return v, f


def cone(radius, height, slices):
    """Apex at y = height, base disc at y = 0 (a closed cone)."""
    v = [(0, height, 0), (0, 0, 0)]
    for k in range(slices):
        a = 2 * math.pi * k / slices
        v.append((radius * math.sin(a), 0, radius * math.cos(a)))
    f = []
    for k in range(slices):
        p, q = 2 + k, 2 + (k + 1) % slices
        f.append((0, p, q))      # side
        f.append((1, q, p))      # base (faces -y)
    return v, f


def check_outward(name, v, f, closed=True):
    """Sanity check: a closed mesh must enclose a positive volume."""
    if not closed:
        return
    vol = 0.0
    for a, b, c in f:
        vol += sum(v[a][i] * cross(v[b], v[c])[i] for i in range(3)) / 6
    assert vol > 0, name


# ---- the bird (scenes/bird.yaml) --------------------------------------------------------


def orient_outward(v, f):
    """Reverses every triangle if the closed mesh encloses a negative volume."""
    vol = 0.0
    for a, b, c in f:
        vol += sum(v[a][i] * cross(v[b], v[c])[i] for i in range(3)) / 6
    return f if vol > 0 else [(a, c, b) for a, b, c in f]


def loft(sections, cap_start, cap_end):
    """A closed tube through rings of points (each ring the same size, in the same turning
    order), closed at each end by a fan to `cap_start` / `cap_end` (a point)."""
    k = len(sections[0])
    v = [cap_start] + [p for ring in sections for p in ring] + [cap_end]
    last = len(v) - 1
    f = []
    for j in range(k):
        f.append((0, 1 + (j + 1) % k, 1 + j))
    for i in range(len(sections) - 1):
        a0, b0 = 1 + i * k, 1 + (i + 1) * k
        for j in range(k):
            jn = (j + 1) % k
            f += [(a0 + j, a0 + jn, b0 + jn), (a0 + j, b0 + jn, b0 + j)]
    e0 = 1 + (len(sections) - 1) * k
    for j in range(k):
        f.append((last, e0 + j, e0 + (j + 1) % k))
    return v, orient_outward(v, f)


def _ray_ellipse(y0, c, phi, ry, rz):
    """Distance along the ray (y0 + d cos phi, d sin phi) in a cross-section plane (y, z) to
    the far side of the ellipse centred (c, 0) with radii ry, rz; 0 if it misses."""
    if ry <= 0 or rz <= 0:
        return 0.0
    cy, sz = math.cos(phi), math.sin(phi)
    a = cy * cy / (ry * ry) + sz * sz / (rz * rz)
    b = 2 * (y0 - c) * cy / (ry * ry)
    cc = (y0 - c) ** 2 / (ry * ry) - 1
    disc = b * b - 4 * a * cc
    if disc < 0:
        return 0.0
    return max(0.0, (-b + math.sqrt(disc)) / (2 * a))


def _bump(x, centre, half):
    """sqrt(1 - ((x - centre) / half)^2) inside, 0 outside: an ellipse's profile."""
    t = (x - centre) / half
    return math.sqrt(1 - t * t) if abs(t) < 1 else 0.0


def bird_body():
    """A streamlined bird body along +X (the head forward), Y up: a torso (an ellipsoid), a
    raised head with a tapering beak, and a flat, widening tail, blended into one smooth
    closed loft (a soft maximum of the parts' cross-sections, ray-cast from the axis)."""
    x_tail, x_beak = -0.40, 0.33
    y_axis = 0.015
    stations = 56
    around = 28
    parts_at = []

    def parts(x):
        out = []
        # torso: 0.44 m long, 0.17 m deep, 0.16 m wide, a little fuller at the chest
        t = _bump(x, 0.0, 0.22)
        chest = 1 + 0.06 * math.exp(-((x - 0.07) / 0.08) ** 2)
        out.append((0.0, 0.085 * t * chest, 0.08 * t * chest))
        # head: a sphere-like part above the front of the torso
        h = _bump(x, 0.205, 0.075)
        out.append((0.05, 0.058 * h, 0.054 * h))
        # beak: a cone tapering from the head to a point
        if 0.22 < x < x_beak:
            s = (x - 0.22) / (x_beak - 0.22)
            r = 0.026 * (1 - s) ** 0.75
            out.append((0.042 - 0.008 * s, 0.8 * r, r))
        # tail: thin in y, widening (a fan) towards its end
        if -0.41 < x < -0.08:
            s = (-0.08 - x) / (0.41 - 0.08)          # 0 at its root, 1 at its end
            out.append((0.018, 0.03 * (1 - s) + 0.009 * s, 0.045 + 0.055 * s * s))
        return out

    def radius(x, phi):
        d = [_ray_ellipse(y_axis, c, phi, ry, rz) for c, ry, rz in parts(x)]
        p = 6.0
        return sum(di ** p for di in d) ** (1 / p)

    sections = []
    for i in range(1, stations):
        # denser stations near both ends, where the profile turns fastest
        u = i / stations
        x = x_tail + (x_beak - x_tail) * (0.5 - 0.5 * math.cos(math.pi * u))
        ring = []
        for j in range(around):
            phi = 2 * math.pi * j / around
            r = max(radius(x, phi), 0.002)
            ring.append((x, y_axis + r * math.cos(phi), r * math.sin(phi)))
        sections.append(ring)
    # the tail ends in a flat edge: close it with a fan to the middle of the last ring
    tail_centre = (sections[0][0][0] - 0.004, sum(p[1] for p in sections[0]) / around, 0.0)
    beak_tip = (x_beak + 0.002, 0.034, 0.0)
    return loft(sections, tail_centre, beak_tip)


def bird_wing():
    """A thin tapered wing: span along +Z from the root (z = -0.27) to the tip (z = +0.25),
    leading edge towards +X, a symmetric airfoil section (NACA 00xx, thicker at the root),
    swept back and rounded at the tip. Symmetric in y, so the other wing is this one turned
    180 degrees about X."""
    z_root, z_tip = -0.27, 0.25
    spans = 24
    around = 20
    sections = []
    for i in range(spans + 1):
        s = i / spans                                   # 0 at the root, 1 at the tip
        z = z_root + (z_tip - z_root) * s
        # planform: chord 0.23 m at the root tapering to a rounded tip, leading edge swept back
        chord = 0.23 * (1 - 0.45 * s) * math.sqrt(max(0.0, 1 - s ** 6)) + 0.012
        x_le = 0.105 - 0.06 * s * s
        x_le -= 0.5 * (0.23 * (1 - 0.45 * s) + 0.012 - chord) * 0.6
        thick = 0.12 - 0.05 * s                          # thickness / chord
        ring = []
        for j in range(around):
            th = 2 * math.pi * j / around
            xi = (1 - math.cos(th)) / 2                  # 0 at the leading edge, 1 at the trailing
            yt = 5 * thick * chord * (0.2969 * math.sqrt(xi) - 0.1260 * xi - 0.3516 * xi ** 2
                                      + 0.2843 * xi ** 3 - 0.1036 * xi ** 4)
            yt = max(yt, 0.0006)
            y = yt if math.sin(th) > 0 else (-yt if math.sin(th) < 0 else 0.0)
            ring.append((x_le - chord * xi, y, z))
        sections.append(ring)
    root_c = (sum(p[0] for p in sections[0]) / around, 0.0, z_root - 0.002)
    tip_c = (sum(p[0] for p in sections[-1]) / around, 0.0, z_tip + 0.004)
    return loft(sections, root_c, tip_c)


# ---- writers ----------------------------------------------------------------------------


def obj(v, f, comment):
    lines = ["# " + c for c in comment.splitlines()]
    lines += ["v %s %s %s" % tuple(fmt(x) for x in p) for p in v]
    lines += ["f %d %d %d" % (a + 1, b + 1, c + 1) for a, b, c in f]
    return "\n".join(lines) + "\n"


def stl_ascii(v, f, name):
    out = ["solid " + name]
    for a, b, c in f:
        n = unit(cross(sub(v[b], v[a]), sub(v[c], v[a])))
        out.append("  facet normal %s %s %s" % tuple(fmt(x) for x in n))
        out.append("    outer loop")
        for i in (a, b, c):
            out.append("      vertex %s %s %s" % tuple(fmt(x) for x in v[i]))
        out.append("    endloop")
        out.append("  endfacet")
    out.append("endsolid " + name)
    return "\n".join(out) + "\n"


def ply_ascii(v, f, comment):
    out = ["ply", "format ascii 1.0", "comment " + comment,
           "element vertex %d" % len(v), "property float x", "property float y",
           "property float z", "element face %d" % len(f),
           "property list uchar int vertex_indices", "end_header"]
    out += ["%s %s %s" % tuple(fmt(x) for x in p) for p in v]
    out += ["3 %d %d %d" % t for t in f]
    return "\n".join(out) + "\n"


def glb(v, f, node_translation):
    """A glTF 2.0 binary file: one node (with a translation), one mesh, one primitive."""
    positions = b"".join(struct.pack("<3f", *p) for p in v)
    indices = b"".join(struct.pack("<3H", *t) for t in f)
    pad = (-len(indices)) % 4
    indices += b"\0" * pad
    binary = indices + positions
    lo = [min(p[i] for p in v) for i in range(3)]
    hi = [max(p[i] for p in v) for i in range(3)]
    # float32 bounds, as the accessor's data has them
    lo = [struct.unpack("<f", struct.pack("<f", x))[0] for x in lo]
    hi = [struct.unpack("<f", struct.pack("<f", x))[0] for x in hi]
    doc = {
        "asset": {"version": "2.0", "generator": "guidesim scripts/make-assets.py"},
        "scene": 0,
        "scenes": [{"nodes": [0]}],
        "nodes": [{"name": "cone", "mesh": 0, "translation": node_translation}],
        "meshes": [{"name": "cone", "primitives": [
            {"attributes": {"POSITION": 1}, "indices": 0, "mode": 4}]}],
        "buffers": [{"byteLength": len(binary)}],
        "bufferViews": [
            {"buffer": 0, "byteOffset": 0, "byteLength": 6 * len(f), "target": 34963},
            {"buffer": 0, "byteOffset": len(indices), "byteLength": len(positions),
             "target": 34962},
        ],
        "accessors": [
            {"bufferView": 0, "componentType": 5123, "count": 3 * len(f), "type": "SCALAR"},
            {"bufferView": 1, "componentType": 5126, "count": len(v), "type": "VEC3",
             "min": lo, "max": hi},
        ],
    }
    text = json.dumps(doc, separators=(",", ":"), sort_keys=True).encode("ascii")
    text += b" " * ((-len(text)) % 4)
    chunks = struct.pack("<I4s", len(text), b"JSON") + text
    chunks += struct.pack("<I4s", len(binary), b"BIN\0") + binary
    return struct.pack("<4sII", b"glTF", 2, 12 + len(chunks)) + chunks


# ---- the assets -------------------------------------------------------------------------


def main():
    root = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "assets")
    out = os.path.abspath(sys.argv[1] if len(sys.argv) > 1 else root)

    v, f = box(0.5, 0.5, 0.5)
    check_outward("cube", v, f)
    write(os.path.join(out, "cube.obj"),
          obj(v, f, "guidesim asset (scripts/make-assets.py): unit cube centred at the origin"))

    v, f = icosphere(0.5, 3)
    check_outward("sphere", v, f)
    write(os.path.join(out, "sphere.stl"), stl_ascii(v, f, "icosphere_r0.5"))

    v, f = floor_grid(20.0, 40, 0.04)
    write(os.path.join(out, "floor_bumps.obj"),
          obj(v, f, "guidesim asset (scripts/make-assets.py): open 20 x 20 m floor, 40 x 40 "
                    "cells,\nbumps of a few cm, facing +Y; use on a static body with "
                    "collision: mesh"))

    v, f = bumpy_track(14.0, 3.0, 280, 6)
    write(os.path.join(out, "bumpy_track.obj"),
          obj(v, f, "guidesim asset (scripts/make-assets.py): open 14 x 3 m track along X, "
                    "humps of 6-14 cm\nacross it on gentle ripples, facing +Y; the wheel's "
                    "floor (collision: mesh)"))

    v, f = ramp(4.0, 2.0, 25.0)
    check_outward("ramp", v, f)
    write(os.path.join(out, "ramp.obj"),
          obj(v, f, "guidesim asset (scripts/make-assets.py): closed wedge, 4 m long, 2 m "
                    "wide,\n25 degree slope rising towards +x, base on y = 0"))

    v, f = torus(0.4, 0.15, 32, 16)
    check_outward("torus", v, f)
    write(os.path.join(out, "torus.ply"),
          ply_ascii(v, f, "guidesim asset (scripts/make-assets.py): torus R 0.4 r 0.15 "
                          "about Y"))

    v, f = cone(0.3, 0.8, 32)
    check_outward("cone", v, f)
    write(os.path.join(out, "cone.glb"), glb(v, f, [0.0, -0.4, 0.0]))

    v, f = box(0.5, 0.5, 0.5, drop_top=True)
    write(os.path.join(out, "test", "open_box.obj"),
          obj(v, f, "guidesim test asset (scripts/make-assets.py): unit cube without its "
                    "top face\n(an open mesh: 4 open edges)"))

    v, f = bird_body()
    check_outward("bird_body", v, f)
    write(os.path.join(out, "bird_body.obj"),
          obj(v, f, "guidesim asset (scripts/make-assets.py): bird body, 0.73 m long along "
                    "+X (head forward),\nY up: torso, head, beak and a flat fanned tail; "
                    "closed, smooth"))

    v, f = bird_wing()
    check_outward("bird_wing", v, f)
    write(os.path.join(out, "bird_wing.obj"),
          obj(v, f, "guidesim asset (scripts/make-assets.py): bird wing, span along +Z from "
                    "the root (z = -0.27)\nto the tip (z = 0.25), leading edge towards +X, "
                    "thin tapered airfoil slab; closed"))


if __name__ == "__main__":
    main()
