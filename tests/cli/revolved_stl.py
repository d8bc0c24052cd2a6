#!/usr/bin/env python3
"""A closed surface of revolution about z, from z = 0 to HEIGHT, as a binary STL (outward).

    revolved_stl.py OUT.stl RADIUS RINGS SEGMENTS [HEIGHT=300]

RADIUS is a Python expression in z (mm; math's names are in scope) giving the radius at
height z. The rings are spaced as cos, denser at the poles, which close in single points.
"""
import math
import struct
import sys

out, expr, rings, segs = sys.argv[1], sys.argv[2], int(sys.argv[3]), int(sys.argv[4])
height = float(sys.argv[5]) if len(sys.argv) > 5 else 300.0
scope = {k: getattr(math, k) for k in dir(math) if not k.startswith("_")}
scope.update(max=max, min=min, abs=abs)


def radius(z):
    return eval(expr, scope, {"z": z})


zs = [height * (1 - math.cos(math.pi * i / rings)) / 2 for i in range(rings + 1)]


def pts(i, j):
    if i in (0, rings):
        return (0.0, 0.0, zs[i])
    t = 2 * math.pi * (j % segs) / segs
    r = radius(zs[i])
    return (r * math.cos(t), r * math.sin(t), zs[i])


tris = []
for i in range(rings):
    for j in range(segs):
        a, b, c, d = pts(i, j), pts(i + 1, j), pts(i + 1, j + 1), pts(i, j + 1)
        if i > 0:
            tris.append((a, d, b))
        if i < rings - 1:
            tris.append((b, d, c))
with open(out, "wb") as f:
    f.write(b"\0" * 80 + struct.pack("<I", len(tris)))
    for t in tris:
        f.write(struct.pack("<3f", 0, 0, 0) + b"".join(struct.pack("<3f", *v) for v in t) + b"\0\0")
