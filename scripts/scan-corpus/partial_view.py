#!/usr/bin/env python3
"""A single-view depth scan of a mesh, as a lidar or Kinect would give it: an orthographic
depth camera looking along --view (x, -x, y, -y, z or -z) of --pixels across, one point per
pixel that sees the mesh, with Gaussian noise of --noise times the size across, written as a
PLY of points only (no faces).

  python3 scripts/scan-corpus/partial_view.py -- build/scan-corpus/scans/bunny-75k.off -z out.ply
"""
import argparse
import os
import random
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import meshkit  # noqa: E402

AXES = {"x": 0, "y": 1, "z": 2}


def depth_points(verts, tris, view, pixels):
    sign = -1.0 if view.startswith("-") else 1.0
    d = AXES[view.lstrip("-+")]
    u, v = [k for k in range(3) if k != d]
    lo, hi = meshkit.bbox(verts)
    size = max(hi[u] - lo[u], hi[v] - lo[v])
    cell = size / pixels
    nu = int((hi[u] - lo[u]) / cell) + 1
    nv = int((hi[v] - lo[v]) / cell) + 1
    # The camera looks along sign * axis d: the nearest surface has the smallest sign * depth.
    zbuf = [[None] * nv for _ in range(nu)]
    for t in tris:
        p = [verts[i] for i in t]
        pu = [(q[u] - lo[u]) / cell for q in p]
        pv = [(q[v] - lo[v]) / cell for q in p]
        pd = [sign * q[d] for q in p]
        den = (pv[1] - pv[2]) * (pu[0] - pu[2]) + (pu[2] - pu[1]) * (pv[0] - pv[2])
        if abs(den) < 1e-12:
            continue
        for i in range(max(0, int(min(pu))), min(nu - 1, int(max(pu))) + 1):
            for j in range(max(0, int(min(pv))), min(nv - 1, int(max(pv))) + 1):
                x, y = i + 0.5, j + 0.5
                a = ((pv[1] - pv[2]) * (x - pu[2]) + (pu[2] - pu[1]) * (y - pv[2])) / den
                b = ((pv[2] - pv[0]) * (x - pu[2]) + (pu[0] - pu[2]) * (y - pv[2])) / den
                c = 1 - a - b
                if a < 0 or b < 0 or c < 0:
                    continue
                z = a * pd[0] + b * pd[1] + c * pd[2]
                if zbuf[i][j] is None or z < zbuf[i][j]:
                    zbuf[i][j] = z
    out = []
    for i in range(nu):
        for j in range(nv):
            if zbuf[i][j] is None:
                continue
            q = [0.0, 0.0, 0.0]
            q[u] = lo[u] + (i + 0.5) * cell
            q[v] = lo[v] + (j + 0.5) * cell
            q[d] = sign * zbuf[i][j]
            out.append(q)
    return out, size


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("mesh")
    ap.add_argument("view", help="x, -x, y, -y, z or -z: the direction the camera looks along")
    ap.add_argument("out", help="a .ply of points")
    ap.add_argument("--pixels", type=int, default=200)
    ap.add_argument("--noise", type=float, default=0.001)
    ap.add_argument("--seed", type=int, default=1)
    a = ap.parse_args()
    verts, tris = meshkit.read_mesh(a.mesh)
    pts, size = depth_points(verts, tris, a.view, a.pixels)
    rng = random.Random(a.seed)
    with open(a.out, "w") as f:
        f.write("ply\nformat ascii 1.0\nelement vertex %d\n" % len(pts))
        f.write("property float x\nproperty float y\nproperty float z\nend_header\n")
        for q in pts:
            f.write("%.7g %.7g %.7g\n" % tuple(c + rng.gauss(0, a.noise * size) for c in q))
    print("partial_view: %d points seen along %s from %s" % (len(pts), a.view, a.mesh))


if __name__ == "__main__":
    main()
