#!/usr/bin/env python3
"""Constructed closed meshes that are either a vessel or a solid, to tell them apart.

Cups, mugs, bowls and vases modelled as one closed surface (the outer wall, the rim, the inner
wall and the floor: the cup's inside a deep concavity open at the top) with walls of 4 to 30 mm,
with or without a handle (a separate closed part through the wall), low-poly or smooth; and
figures of 2 to 6 closed parts that overlap (a pole through a coat with its arms out, a head, a
hat; a torso with arms and legs into it; a snowman), slim and stout. A figure is a solid: its
parts are united, and the overlaps (winding number 2) are no cavity.

  closed_shapes.py OUT_DIR            writes OUT_DIR/CASE.stl for every case and prints them
  closed_shapes.py OUT_DIR CASE [...] only those

z up, in mm.
"""
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import meshkit as m  # noqa: E402
from thin_vessels import Builder, vessel  # noqa: E402


def cup_profile(h, r0, r1):
    return lambda z: r0 + (r1 - r0) * z / h


def vase_profile(h, r):
    return lambda z: r * (0.6 + 0.45 * math.sin(math.pi * min(1.0, z / (0.75 * h))) - 0.15 * max(0.0, z / h - 0.75))


def bowl_profile(h, r):
    return lambda z: r * (0.55 + 0.45 * math.sqrt(max(0.0, z / h)))


def prism(b, outline, y0, y1, kernel):
    """A closed prism of a star-shaped outline in the xz plane (seen from `kernel`), y0..y1."""
    start = len(b.f)
    n = len(outline)
    front = [b.point((x, y0, z)) for x, z in outline]
    back = [b.point((x, y1, z)) for x, z in outline]
    cf, cb = b.point((kernel[0], y0, kernel[1])), b.point((kernel[0], y1, kernel[1]))
    for i in range(n):
        j = (i + 1) % n
        b.f.append((cf, front[i], front[j]))
        b.f.append((cb, back[j], back[i]))
        b.f.extend([(front[i], back[i], back[j]), (front[i], back[j], front[j])])
    b.orient_from(start)


def tube(b, a, c, r, nu):
    """A closed cylinder from a to c."""
    start = len(b.f)
    ax = [c[i] - a[i] for i in range(3)]
    length = math.sqrt(sum(x * x for x in ax))
    ax = [x / length for x in ax]
    t = [1, 0, 0] if abs(ax[0]) < 0.9 else [0, 1, 0]
    u = [ax[1] * t[2] - ax[2] * t[1], ax[2] * t[0] - ax[0] * t[2], ax[0] * t[1] - ax[1] * t[0]]
    lu = math.sqrt(sum(x * x for x in u))
    u = [x / lu for x in u]
    w = [ax[1] * u[2] - ax[2] * u[1], ax[2] * u[0] - ax[0] * u[2], ax[0] * u[1] - ax[1] * u[0]]
    rings = []
    for p in (a, c):
        base = len(b.v)
        for k in range(nu):
            co, si = math.cos(2 * math.pi * k / nu), math.sin(2 * math.pi * k / nu)
            b.v.append(tuple(p[i] + r * (co * u[i] + si * w[i]) for i in range(3)))
        rings.append(base)
    b.band(rings[0], rings[1], nu)
    b.fan(b.point(tuple(a)), rings[0], nu, up=False)
    b.fan(b.point(tuple(c)), rings[1], nu, up=True)
    b.orient_from(start)


def sphere(b, c, r, n=10, k=16):
    start = len(b.f)
    rz = [(r * math.cos(math.pi * i / n - math.pi / 2), c[2] + r * math.sin(math.pi * i / n - math.pi / 2))
          for i in range(1, n)]
    base = len(b.v)
    rings = [b.ring(rr, z, k) for rr, z in rz]
    for a, d in zip(rings, rings[1:]):
        b.band(a, d, k)
    b.fan(b.point((0.0, 0.0, c[2] - r)), rings[0], k, up=False)
    b.fan(b.point((0.0, 0.0, c[2] + r)), rings[-1], k, up=True)
    for i in range(base, len(b.v)):
        x, y, z = b.v[i]
        b.v[i] = (x + c[0], y + c[1], z)
    b.orient_from(start)


def cone(b, z0, z1, r, nu):
    start = len(b.f)
    ring = b.ring(r, z0, nu)
    b.fan(b.point((0.0, 0.0, z0)), ring, nu, up=False)
    b.fan(b.point((0.0, 0.0, z1)), ring, nu, up=True)
    b.orient_from(start)


def cup(wall, h, shape, handle, nu):
    b = Builder()
    if shape == "cup":
        profile = cup_profile(h, 0.3 * h, 0.36 * h)
    elif shape == "vase":
        profile = vase_profile(h, 0.3 * h)
    else:
        profile = bowl_profile(h, 0.9 * h)
    nz = max(4, nu // 3)
    vessel(b, profile, wall, nu, nz, True, top=h)
    if handle:  # a ring in the xz plane, its inner side 3 mm into the wall
        r = profile(0.55 * h)
        big, small = 0.22 * h, max(5.0, 0.045 * h)
        b.torus((r + big + small - 3, 0, 0.55 * h), big, small, nu=max(12, nu), nv=max(8, nu // 2))
    return b


def figure(kind, nu):
    b = Builder()
    if kind.startswith("scarecrow"):
        stout = kind.endswith("stout")
        depth = 60 if stout else 26
        w, arms = (50, 125) if stout else (32, 115)
        outline = [(-w, 110), (w, 110), (w, 200), (arms, 200), (arms, 225), (-arms, 225), (-arms, 200),
                   (-w, 200)]
        tube(b, (0, 0, 0), (0, 0, 262), 9 if not stout else 14, nu)  # the pole
        prism(b, outline, -depth / 2, depth / 2, (0, 212))  # the coat, arms out
        sphere(b, (0, 0, 252), 24 if not stout else 32, n=max(6, nu // 2), k=nu)  # the head
        cone(b, 268 if not stout else 276, 300, 34 if not stout else 42, nu)  # the hat
    elif kind.startswith("stickman"):
        stout = kind.endswith("stout")
        k = 1.8 if stout else 1.0
        tube(b, (0, 0, 150), (0, 0, 255), 18 * k, nu)  # torso
        tube(b, (-12, 0, 0), (-12, 0, 160), 9 * k, nu)  # legs into it
        tube(b, (12, 0, 0), (24, 0, 160), 9 * k, nu)
        tube(b, (0, 0, 240), (110, 0, 190), 7 * k, nu)  # arms into it
        tube(b, (0, 0, 240), (-100, 0, 270), 7 * k, nu)
        sphere(b, (0, 0, 275), 25, n=max(6, nu // 2), k=nu)  # head
    elif kind == "snowman":
        sphere(b, (0, 0, 60), 60, n=max(6, nu // 2), k=nu)
        sphere(b, (0, 0, 150), 45, n=max(6, nu // 2), k=nu)
        sphere(b, (0, 0, 220), 32, n=max(6, nu // 2), k=nu)
        cone(b, 240, 300, 30, nu)
    elif kind == "pole-body":
        sphere(b, (0, 0, 150), 80, n=max(6, nu // 2), k=nu)
        tube(b, (0, 0, 0), (0, 0, 300), 12, nu)
    return b


CASES = {}
for wall in (4, 8, 12, 20, 30):
    for h in (210, 300):
        for handle in (False, True):
            for nu, res in ((12, "lowpoly"), (64, "smooth")):
                name = f"cup-w{wall}-h{h}{'-handle' if handle else ''}-{res}"
                CASES[name] = ("cup", wall, h, handle, nu)
for wall in (8, 20):
    CASES[f"vase-w{wall}-smooth"] = ("vase", wall, 300, False, 64)
    CASES[f"bowl-w{wall}-lowpoly"] = ("bowl", wall, 200, False, 16)
for kind in ("scarecrow-slim", "scarecrow-stout", "stickman-slim", "stickman-stout", "snowman", "pole-body"):
    for nu, res in ((12, "lowpoly"), (40, "smooth")):
        CASES[f"{kind}-{res}"] = ("figure", kind, nu)


def build(name):
    spec = CASES[name]
    if spec[0] == "figure":
        return figure(spec[1], spec[2])
    return cup(spec[1], spec[2], spec[0], spec[3], spec[4])


def main():
    args = sys.argv[1:]
    out = args[0]
    os.makedirs(out, exist_ok=True)
    for name in args[1:] or list(CASES):
        b = build(name)
        path = os.path.join(out, name + ".stl")
        m.write_stl(path, b.v, b.f)
        print(f"{path}: {len(b.f)} triangles")


if __name__ == "__main__":
    main()
