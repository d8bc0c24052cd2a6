#!/usr/bin/env python3
"""Constructed thin vessels in parts, as a model or a scan of a jar or a mug holds them.

A lathed body 300 mm tall whose wall (both faces) is WALL mm thick, open at the mouth: its two
faces joined at the rim (one closed surface) or not (two open sheets, as a scan of the inside and
the outside gives), and separate parts: a lid on the mouth or in it, a knob on the lid, handles
touching or through the body, a foot ring.

  thin_vessels.py OUT_DIR [--fine]      writes OUT_DIR/CASE.stl for every case and prints them
  thin_vessels.py OUT_DIR CASE [...]    only those

Cases are named by what they hold; every one is 300 mm tall, z up, in mm.
"""
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import meshkit as m  # noqa: E402


def jar_profile(z):
    """The outer radius of a jar at height z (0..300): a foot, a belly, a neck and a lip."""
    t = z / 300.0
    return 70 + 45 * math.sin(math.pi * min(1.0, t / 0.8)) ** 0.8 - (12 * (t - 0.8) / 0.2 if t > 0.8 else 0) + (
        8 * ((t - 0.93) / 0.07) ** 2 if t > 0.93 else 0)


def mug_profile(z):
    """A mug: nearly cylindrical, slightly wider at the top."""
    return 95 + 8 * z / 300.0


def _offset_profile(zs, rs, d):
    """The profile polyline offset by d inward along its 2D normal (towards the axis)."""
    out = []
    for k in range(len(zs)):
        a, b = max(0, k - 1), min(len(zs) - 1, k + 1)
        dz, dr = zs[b] - zs[a], rs[b] - rs[a]
        length = math.hypot(dz, dr)
        # the wall's outward normal in (r, z) is (dz, -dr) / length; inward is its opposite
        out.append((rs[k] - d * dz / length, zs[k] + d * dr / length))
    return out


class Builder:
    def __init__(self):
        self.v, self.f = [], []

    def ring(self, r, z, nu, phase=0.0):
        base = len(self.v)
        for i in range(nu):
            u = 2 * math.pi * (i + phase) / nu
            self.v.append((r * math.cos(u), r * math.sin(u), z))
        return base

    def point(self, p):
        self.v.append(p)
        return len(self.v) - 1

    def band(self, a, b, nu, flip=False):
        """Quads between ring a and ring b (b above a), facing outward unless flip."""
        for i in range(nu):
            j = (i + 1) % nu
            t1, t2 = (a + i, a + j, b + j), (a + i, b + j, b + i)
            if flip:
                t1, t2 = (t1[0], t1[2], t1[1]), (t2[0], t2[2], t2[1])
            self.f.extend([t1, t2])

    def fan(self, centre, ring, nu, up):
        """A disc closing a ring; `up` makes it face +z."""
        for i in range(nu):
            j = (i + 1) % nu
            self.f.append((centre, ring + i, ring + j) if up else (centre, ring + j, ring + i))

    def lathe(self, rz, nu, close_bottom=True, flip=False):
        """A surface of revolution through (r, z) points from the bottom up; facing away from
        the axis unless flip. The bottom closed by a fan at r=0."""
        rings = [self.ring(r, z, nu) for r, z in rz]
        for a, b in zip(rings, rings[1:]):
            self.band(a, b, nu, flip)
        if close_bottom:
            c = self.point((0.0, 0.0, rz[0][1]))
            self.fan(c, rings[0], nu, up=flip)
        return rings

    def torus(self, centre, big, small, axis="y", nu=40, nv=14, arc=(0.0, 2 * math.pi)):
        base = len(self.v)
        for i in range(nu):
            u = arc[0] + (arc[1] - arc[0]) * i / nu
            for j in range(nv):
                w = 2 * math.pi * j / nv
                r = big + small * math.cos(w)
                a, b, c = r * math.cos(u), small * math.sin(w), r * math.sin(u)
                p = (a, b, c) if axis == "y" else (a, c, b)
                self.v.append((centre[0] + p[0], centre[1] + p[1], centre[2] + p[2]))
        at = lambda i, j: base + (i % nu) * nv + j % nv
        start = len(self.f)
        for i in range(nu):
            for j in range(nv):
                a, b, c, d = at(i, j), at(i, j + 1), at(i + 1, j + 1), at(i + 1, j)
                self.f.extend([(a, b, c), (a, c, d)])
        self.orient_from(start)

    def cylinder(self, r_out, z0, z1, nu, r_in=0.0):
        """A closed cylinder (r_in 0) or tube with a rectangular section, facing out."""
        start = len(self.f)
        a, b = self.ring(r_out, z0, nu), self.ring(r_out, z1, nu)
        self.band(a, b, nu)
        if r_in > 0:
            c, d = self.ring(r_in, z0, nu), self.ring(r_in, z1, nu)
            self.band(c, d, nu, flip=True)
            self.band(c, a, nu)  # bottom annulus (rings at the same z: direction by orient)
            self.band(b, d, nu)
        else:
            self.fan(self.point((0.0, 0.0, z0)), a, nu, up=False)
            self.fan(self.point((0.0, 0.0, z1)), b, nu, up=True)
        self.orient_from(start)

    def orient_from(self, start):
        """Flip the triangles from `start` on if they enclose a negative volume."""
        part = self.f[start:]
        if m.signed_volume(self.v, part) < 0:
            self.f[start:] = [(a, c, b) for a, b, c in part]


def vessel(b, profile, wall, nu, nz, joined, top=300.0):
    """The body: outer wall with its base, inner wall with its floor, joined at the rim or not."""
    zs = [top * k / nz for k in range(nz + 1)]
    rs = [profile(z) for z in zs]
    outer = list(zip(rs, zs))
    inner = [(r, z) for r, z in _offset_profile(zs, rs, wall) if z >= wall]
    # The inner floor at z = wall, the inner wall up to the rim's height.
    inner[0] = (inner[0][0], wall)
    inner[-1] = (inner[-1][0], top)
    ro = b.lathe(outer, nu)
    ri = b.lathe(inner, nu, flip=True)
    if joined:
        b.band(ro[-1], ri[-1], nu)  # the rim: outer top ring to inner top ring
    return rs[-1], inner[-1][0]


CASES = {
    # name: (profile, wall, joined, parts)
    "jar-joined": ("jar", 4, True, []),
    "jar-two-sheet": ("jar", 4, False, []),
    "jar-joined-lid-on": ("jar", 4, True, ["lid-on", "knob"]),
    "jar-two-sheet-lid-on": ("jar", 4, False, ["lid-on", "knob"]),
    "jar-joined-lid-in": ("jar", 4, True, ["lid-in"]),
    "jar-two-sheet-5-parts": ("jar", 3, False, ["lid-on", "knob", "handles-touch", "foot"]),
    "jar-joined-5-parts": ("jar", 3, True, ["lid-on", "knob", "handles-touch", "foot"]),
    "jar-joined-handles-through": ("jar", 5, True, ["handles-through"]),
    "jar-two-sheet-handles-through": ("jar", 5, False, ["handles-through"]),
    "jar-joined-wall-2": ("jar", 2, True, ["foot"]),
    "jar-joined-wall-6": ("jar", 6, True, ["handles-touch"]),
    "jar-two-sheet-handles-foot-lid-in": ("jar", 4, False, ["handles-touch", "foot", "lid-in"]),
    "jar-joined-lid-gap": ("jar", 4, True, ["lid-gap", "knob-gap"]),
    "jar-joined-handles-gap": ("jar", 4, True, ["handles-gap"]),
    "mug-two-sheet-handle": ("mug", 5, False, ["mug-handle"]),
    "mug-joined-handle": ("mug", 5, True, ["mug-handle"]),
}


def build(name, fine):
    profile_name, wall, joined, parts = CASES[name]
    profile = jar_profile if profile_name == "jar" else mug_profile
    nu, nz = (200, 120) if fine else (40, 18)
    b = Builder()
    r_rim, r_in = vessel(b, profile, wall, nu, nz, joined)
    small = max(12, nu // 4)
    for p in parts:
        if p == "lid-on":  # a disc on the rim, a little wider than the mouth
            b.cylinder(r_rim + 4, 300, 308, nu)
        elif p == "lid-gap":  # a lid modelled 1.5 mm above the rim
            b.cylinder(r_rim + 4, 301.5, 309.5, nu)
        elif p == "knob-gap":  # a knob 1 mm above that lid
            b.cylinder(14, 310.5, 328.5, small)
        elif p == "knob":  # on the lid
            b.cylinder(14, 308, 326, small)
        elif p == "lid-in":  # a plug in the neck, its top at the rim, clear of the wall
            b.cylinder(r_in - 1.5, 272, 300, nu)
        elif p == "handles-touch":  # rings in the xz plane, 2 mm into the shoulder
            z = 200
            r = jar_profile(z)
            for s in (1, -1):
                b.torus((s * (r + 35), 0, z), 30, 7, nu=max(24, nu // 2), nv=max(10, nu // 12))
        elif p == "handles-gap":  # rings 1 mm clear of the shoulder
            z = 200
            r = jar_profile(z)
            for s in (1, -1):
                b.torus((s * (r + 38), 0, z), 30, 7, nu=max(24, nu // 2), nv=max(10, nu // 12))
        elif p == "handles-through":  # rings whose inner side passes through the wall
            z = 200
            r = jar_profile(z)
            for s in (1, -1):
                b.torus((s * (r + 20), 0, z), 30, 7, nu=max(24, nu // 2), nv=max(10, nu // 12))
        elif p == "foot":  # a ring under the base
            b.cylinder(profile(0) + 2, -12, 0, nu, r_in=profile(0) - 14)
        elif p == "mug-handle":  # a ring on the side, 3 mm into the wall
            r = mug_profile(150)
            b.torus((r + 61, 0, 150), 55, 9, nu=max(24, nu // 2), nv=max(10, nu // 12))
    return b


def main():
    args = [a for a in sys.argv[1:] if not a.startswith("--")]
    fine = "--fine" in sys.argv
    out = args[0]
    os.makedirs(out, exist_ok=True)
    names = args[1:] or list(CASES)
    for name in names:
        b = build(name, fine)
        path = os.path.join(out, name + ".stl")
        m.write_stl(path, b.v, b.f)
        print(f"{path}: {len(b.f)} triangles")


if __name__ == "__main__":
    main()
