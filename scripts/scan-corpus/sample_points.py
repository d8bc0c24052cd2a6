#!/usr/bin/env python3
"""A sparse point cloud of a whole object, as a coarse scanner or a thinned scan gives it.

    python3 scripts/scan-corpus/sample_points.py MESH OUT.{off,ply} --points 1600
        [--how uniform|decimate] [--normals] [--noise 0.002] [--seed 1]
        [--cap 0.1 [--cap-dir 0,0,-1]] [--density 3]

uniform: points uniform on the surface (area-weighted triangles, uniform in each);
decimate: the vertices of a decimated mesh (vertex clustering on a grid sized to give about
--points cells: one averaged vertex per cell); vertices: the mesh's own vertices (a random
subset when there are more; a scan's holes stay unsampled). --normals writes a normal per point (NOFF, or
PLY nx ny nz); --noise moves every point by a Gaussian of that fraction of the box diagonal.
--cap drops the points of a cap of that share of the points (those furthest along --cap-dir,
random for the seed unless given): a region the scanner never saw. --density R keeps a point
with a probability falling linearly from 1 to 1/R along x: uneven density. Uniform samples
draw more first so that --points are left. Deterministic for a seed. Dev cases for sherd's points path (whole-object clouds).
"""
import argparse
import math
import os
import random
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import meshkit  # noqa: E402


def sub(a, b):
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2])


def cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def unit(a):
    n = math.sqrt(a[0] ** 2 + a[1] ** 2 + a[2] ** 2)
    return (a[0] / n, a[1] / n, a[2] / n) if n > 0 else (0.0, 0.0, 1.0)


def uniform(verts, tris, n, rng):
    cum, total = [], 0.0
    for t in tris:
        a, b, c = (verts[i] for i in t)
        total += 0.5 * math.sqrt(sum(x * x for x in cross(sub(b, a), sub(c, a))))
        cum.append(total)
    import bisect
    out = []
    for _ in range(n):
        k = min(bisect.bisect_left(cum, rng.random() * total), len(tris) - 1)
        a, b, c = (verts[i] for i in tris[k])
        u, v = rng.random(), rng.random()
        if u + v > 1:
            u, v = 1 - u, 1 - v
        p = tuple(a[i] + u * (b[i] - a[i]) + v * (c[i] - a[i]) for i in range(3))
        out.append((p, unit(cross(sub(b, a), sub(c, a)))))
    return out


def decimate(verts, tris, n):
    normals = [[0.0, 0.0, 0.0] for _ in verts]
    for t in tris:
        a, b, c = (verts[i] for i in t)
        f = cross(sub(b, a), sub(c, a))
        for i in t:
            for k in range(3):
                normals[i][k] += f[k]
    used = sorted({i for t in tris for i in t})
    lo, hi = meshkit.bbox(verts)
    # Cells of side h over a surface of area A give about A / h^2 cells; search h for n.
    area = meshkit.surface_area(verts, tris)
    h = math.sqrt(area / n)
    for _ in range(30):
        cells = {}
        for i in used:
            key = tuple(int(math.floor((verts[i][k] - lo[k]) / h)) for k in range(3))
            cells.setdefault(key, []).append(i)
        if abs(len(cells) - n) <= 0.03 * n:
            break
        h *= math.sqrt(len(cells) / n)
    out = []
    for key in sorted(cells):
        ids = cells[key]
        p = tuple(sum(verts[i][k] for i in ids) / len(ids) for k in range(3))
        nn = unit(tuple(sum(normals[i][k] for i in ids) for k in range(3)))
        out.append((p, nn))
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("mesh")
    ap.add_argument("out")
    ap.add_argument("--points", type=int, default=1600)
    ap.add_argument("--how", choices=["uniform", "decimate", "vertices"], default="uniform")
    ap.add_argument("--normals", action="store_true")
    ap.add_argument("--noise", type=float, default=0.0)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--cap", type=float, default=0.0)
    ap.add_argument("--cap-dir", default="")
    ap.add_argument("--density", type=float, default=1.0)
    a = ap.parse_args()
    verts, tris = meshkit.read_mesh(a.mesh)
    rng = random.Random(a.seed)
    lo, hi = meshkit.bbox(verts)
    # Uniform: draw enough that the cap and the thinning leave about --points.
    keep = (1 - a.cap) * (0.5 + 0.5 / a.density)
    n = int(round(a.points / keep))
    if a.how == "uniform":
        pts = uniform(verts, tris, n, rng)
    elif a.how == "decimate":
        pts = decimate(verts, tris, a.points)
    else:
        pts = [(v, (0.0, 0.0, 1.0)) for v in verts]
        rng.shuffle(pts)
        pts = pts[:n]
    if a.density > 1:
        def kept(p):
            t = (p[0] - lo[0]) / max(hi[0] - lo[0], 1e-12)
            return rng.random() < 1 - t * (1 - 1 / a.density)
        pts = [(p, nn) for p, nn in pts if kept(p)]
    if a.cap > 0:
        if a.cap_dir:
            d = unit(tuple(float(x) for x in a.cap_dir.split(",")))
        else:
            d = unit((rng.gauss(0, 1), rng.gauss(0, 1), rng.gauss(0, 1)))
        c = tuple(sum(p[k] for p, _ in pts) / len(pts) for k in range(3))
        along = sorted(sum((p[k] - c[k]) * d[k] for k in range(3)) for p, _ in pts)
        cut = along[int((1 - a.cap) * (len(along) - 1))]
        pts = [(p, nn) for p, nn in pts if sum((p[k] - c[k]) * d[k] for k in range(3)) < cut]
    sigma = a.noise * math.sqrt(sum((hi[k] - lo[k]) ** 2 for k in range(3)))
    if sigma > 0:
        pts = [(tuple(p[k] + rng.gauss(0, sigma) for k in range(3)), n) for p, n in pts]
    with open(a.out, "w") as f:
        if a.out.endswith(".ply"):
            f.write("ply\nformat ascii 1.0\nelement vertex %d\n" % len(pts))
            f.write("property float x\nproperty float y\nproperty float z\n")
            if a.normals:
                f.write("property float nx\nproperty float ny\nproperty float nz\n")
            f.write("end_header\n")
        else:
            f.write("%s\n%d 0 0\n" % ("NOFF" if a.normals else "OFF", len(pts)))
        for p, n in pts:
            f.write("%.6g %.6g %.6g" % p)
            if a.normals:
                f.write(" %.4f %.4f %.4f" % n)
            f.write("\n")
    print("sample_points: %s: %d points (%s%s, noise %g, cap %g, density %g:1)" % (
        a.out, len(pts), a.how, ", normals" if a.normals else "", a.noise, a.cap, a.density))


if __name__ == "__main__":
    main()
