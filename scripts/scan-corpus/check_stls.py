#!/usr/bin/env python3
"""Independent checker of a sherd output folder (python3 stdlib only, no sherd code).

    python3 scripts/scan-corpus/check_stls.py out/NAME [--json FILE] [--min-across 50.8] [--quiet]

For every stl/piece_NN.stl and stl/core*.stl it reads the STL (binary or ASCII), welds the
vertices by exact position and counts:
  degenerate   triangles of zero area (two equal corners, or exactly collinear)
  boundary     edges used by one triangle
  non-manifold edges used by three or more triangles (with boundary: every edge used != 2 times)
  components   connected parts, triangles joined through shared edges
  volume       signed volume (positive: outward-facing)
  across       the piece's size across as sherd defines it (src/sherd/search/metrics.h):
               faces whose normal n and centroid direction u from O (the origin of the
               puzzle frame) have n.u > 0.02 are outer; c = the normalised outer-area-weighted
               mean of their centroids; the piece's vertices are projected on the plane
               through O perpendicular to c and the size across is the least width (minimal
               caliper width) of their convex hull. Reimplemented here from the definition.
  magnets      manifest.json's magnets.found / placed, the holes listed in scad/piece_NN.scad
               (axis, r0, r1, radius) and how many of those are really in the STL: the point
               on the axis halfway down the hole is outside the solid while points 1.5 mm
               beyond the hole's wall, at the same depth, are inside (ray-parity tests).
It prints a table, and exits 1 when a printed piece (manifest "print": true) has more than one
component, a boundary or non-manifold edge, a degenerate triangle, is less than --min-across
mm across, or (unless it is a base piece) has no magnet; 2 when the folder has no pieces.
Core parts (stl/core*.stl) fail on the same edge and triangle defects; their components are
only reported (a section cut through ears or limbs may fall into parts).
"""
import argparse
import glob
import json
import math
import os
import re
import sys

import meshkit

FACING_COSINE = 0.02


# ------------------------------------------------------------------ reading


def read_stl(path):
    """Binary or ASCII STL, vertices welded by exact position (meshkit's reader, not sherd's)."""
    with open(path, "rb") as f:
        return meshkit.read_stl_bytes(f.read())


# ------------------------------------------------------------------ topology


def cross(u, v):
    return (u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0])


def perpendicular_basis(u):
    """Two unit vectors perpendicular to unit vector u and to each other."""
    ref = (1.0, 0.0, 0.0) if abs(u[0]) < 0.9 else (0.0, 1.0, 0.0)
    e1 = cross(u, ref)
    l1 = math.sqrt(dot(e1, e1))
    e1 = (e1[0] / l1, e1[1] / l1, e1[2] / l1)
    return e1, cross(u, e1)


def sub(a, b):
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2])


def dot(u, v):
    return u[0] * v[0] + u[1] * v[1] + u[2] * v[2]


def topology(verts, tris):
    edge_use = {}
    degenerate = 0
    for k, (a, b, c) in enumerate(tris):
        if a == b or b == c or a == c:
            degenerate += 1
        else:
            n = cross(sub(verts[b], verts[a]), sub(verts[c], verts[a]))
            if n == (0.0, 0.0, 0.0):
                degenerate += 1
        for u, v in ((a, b), (b, c), (c, a)):
            if u == v:
                continue
            e = (u, v) if u < v else (v, u)
            lst = edge_use.get(e)
            if lst is None:
                edge_use[e] = [k]
            else:
                lst.append(k)
    boundary = sum(1 for l in edge_use.values() if len(l) == 1)
    nonmanifold = sum(1 for l in edge_use.values() if len(l) > 2)
    parent = list(range(len(tris)))

    def find(x):
        while parent[x] != x:
            parent[x] = parent[parent[x]]
            x = parent[x]
        return x

    for l in edge_use.values():
        r0 = find(l[0])
        for k in l[1:]:
            r = find(k)
            if r != r0:
                parent[r] = r0
    part_vol = {}
    for k, (a, b, c) in enumerate(tris):
        r = find(k)
        part_vol[r] = part_vol.get(r, 0.0) + dot(verts[a], cross(verts[b], verts[c])) / 6.0
    parts = sorted(part_vol.values(), reverse=True)
    return {"triangles": len(tris), "degenerate": degenerate, "boundary_edges": boundary,
            "nonmanifold_edges": nonmanifold, "components": len(parts), "volume_mm3": sum(parts),
            "part_volumes_mm3": parts}


# ------------------------------------------------------------------ size across


def convex_hull(points):
    pts = sorted(set(points))
    if len(pts) < 3:
        return pts

    def turn(o, a, b):
        return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])

    lower, upper = [], []
    for p in pts:
        while len(lower) >= 2 and turn(lower[-2], lower[-1], p) <= 0:
            lower.pop()
        lower.append(p)
    for p in reversed(pts):
        while len(upper) >= 2 and turn(upper[-2], upper[-1], p) <= 0:
            upper.pop()
        upper.append(p)
    return lower[:-1] + upper[:-1]


def min_width(points):
    """Least width over all directions of a 2D point set: for a convex polygon it is
    attained with one side flush against a hull edge (rotating calipers)."""
    h = convex_hull(points)
    m = len(h)
    if m < 3:
        return 0.0
    best = float("inf")
    j = 1
    for i in range(m):
        a, b = h[i], h[(i + 1) % m]
        ex, ey = b[0] - a[0], b[1] - a[1]
        length = math.hypot(ex, ey)
        if length == 0:
            continue

        def dist(p):
            return (ex * (p[1] - a[1]) - ey * (p[0] - a[0])) / length

        while dist(h[(j + 1) % m]) > dist(h[j]):
            j = (j + 1) % m
        best = min(best, dist(h[j]))
    return best


def size_across(verts, tris, origin=(0.0, 0.0, 0.0)):
    moment = [0.0, 0.0, 0.0]
    outer_area = 0.0
    for a, b, c in tris:
        pa, pb, pc = sub(verts[a], origin), sub(verts[b], origin), sub(verts[c], origin)
        n = cross(sub(pb, pa), sub(pc, pa))
        twice = math.sqrt(dot(n, n))
        if twice == 0:
            continue
        g = ((pa[0] + pb[0] + pc[0]) / 3, (pa[1] + pb[1] + pc[1]) / 3, (pa[2] + pb[2] + pc[2]) / 3)
        r = math.sqrt(dot(g, g))
        if r == 0:
            continue
        if dot(n, g) / (twice * r) > FACING_COSINE:
            area = twice / 2
            outer_area += area
            moment[0] += g[0] * area
            moment[1] += g[1] * area
            moment[2] += g[2] * area
    ln = math.sqrt(dot(moment, moment))
    if ln == 0:
        return 0.0, outer_area
    c = (moment[0] / ln, moment[1] / ln, moment[2] / ln)
    e1, e2 = perpendicular_basis(c)
    proj = [(dot(sub(v, origin), e1), dot(sub(v, origin), e2)) for v in verts]
    return min_width(proj), outer_area


# ------------------------------------------------------------------ inside tests (ray parity)


class Inside:
    """Point-in-solid by the parity of ray crossings along +x, +y and +z (majority of 3);
    triangles bucketed on a grid of the two other coordinates so a query is cheap."""

    def __init__(self, verts, tris, cells=64):
        self.v, self.t = verts, tris
        self.cells = cells
        lo = [min(p[i] for p in verts) for i in range(3)]
        hi = [max(p[i] for p in verts) for i in range(3)]
        self.lo, self.hi = lo, hi
        self.grids = {}

    def _grid(self, axis):
        if axis in self.grids:
            return self.grids[axis]
        i, j = [k for k in range(3) if k != axis]
        lo, hi, n = self.lo, self.hi, self.cells
        si = (hi[i] - lo[i]) / n or 1.0
        sj = (hi[j] - lo[j]) / n or 1.0
        grid = {}
        for k, t in enumerate(self.t):
            ps = [self.v[x] for x in t]
            i0 = int((min(p[i] for p in ps) - lo[i]) / si)
            i1 = int((max(p[i] for p in ps) - lo[i]) / si)
            j0 = int((min(p[j] for p in ps) - lo[j]) / sj)
            j1 = int((max(p[j] for p in ps) - lo[j]) / sj)
            for a in range(max(i0, 0), min(i1, n - 1) + 1):
                for b in range(max(j0, 0), min(j1, n - 1) + 1):
                    grid.setdefault((a, b), []).append(k)
        self.grids[axis] = (grid, i, j, si, sj)
        return self.grids[axis]

    def _crossings(self, p, axis):
        grid, i, j, si, sj = self._grid(axis)
        a = int((p[i] - self.lo[i]) / si)
        b = int((p[j] - self.lo[j]) / sj)
        count = 0
        for k in grid.get((a, b), ()):
            A, B, C = (self.v[x] for x in self.t[k])
            # 2D point-in-triangle in the (i, j) plane, then the hit's axis coordinate > p's
            d1 = (B[i] - A[i]) * (p[j] - A[j]) - (B[j] - A[j]) * (p[i] - A[i])
            d2 = (C[i] - B[i]) * (p[j] - B[j]) - (C[j] - B[j]) * (p[i] - B[i])
            d3 = (A[i] - C[i]) * (p[j] - C[j]) - (A[j] - C[j]) * (p[i] - C[i])
            if not ((d1 > 0 and d2 > 0 and d3 > 0) or (d1 < 0 and d2 < 0 and d3 < 0)):
                continue
            area = d1 + d2 + d3
            z = (d2 * A[axis] + d3 * B[axis] + d1 * C[axis]) / area
            if z > p[axis]:
                count += 1
        return count

    def __call__(self, p):
        if any(p[k] < self.lo[k] or p[k] > self.hi[k] for k in range(3)):
            return False
        votes = sum(self._crossings(p, axis) % 2 for axis in range(3))
        return votes >= 2


def scad_holes(path, list_name="holes"):
    """[axis, r0, r1, radius, origin] entries of `holes = [...]` in a .scad file (origin O when
    the entry has only four; a radius named magnet_hole_r is read from params.scad beside it)."""
    try:
        with open(path) as f:
            txt = f.read()
    except OSError:
        return None
    m = re.search(r"^\s*" + list_name + r"\s*=\s*\[", txt, re.M)
    if not m:
        return None
    depth, start = 0, m.end() - 1
    for end in range(start, len(txt)):  # the list's own closing bracket
        depth += {"[": 1, "]": -1}.get(txt[end], 0)
        if depth == 0:
            break
    body = txt[start:end + 1]
    if "magnet_hole_r" in body:
        try:
            with open(os.path.join(os.path.dirname(path), "params.scad")) as f:
                pm = re.search(r"^magnet_hole_r\s*=\s*([-0-9.e+]+)\s*;", f.read(), re.M)
            body = body.replace("magnet_hole_r", pm.group(1))
        except (OSError, AttributeError):
            return None
    try:
        entries = json.loads(body)
    except ValueError:
        return None
    return [e if len(e) >= 5 else list(e) + [[0.0, 0.0, 0.0]] for e in entries]


def line_crossings(tris3, origin, u):
    """Sorted t of every crossing of the whole line origin + t u with the triangles
    (Moller-Trumbore, both signs of t), near-equal hits merged."""
    out = []
    for A, B, C in tris3:
        e1 = sub(B, A)
        e2 = sub(C, A)
        pv = cross(u, e2)
        det = dot(e1, pv)
        if abs(det) < 1e-14:
            continue
        tv = sub(origin, A)
        a = dot(tv, pv) / det
        if a < 0 or a > 1:
            continue
        qv = cross(tv, e1)
        b = dot(u, qv) / det
        if b < 0 or a + b > 1:
            continue
        out.append(dot(e2, qv) / det)
    out.sort()
    merged = []
    for t in out:
        if not merged or t - merged[-1] > 1e-7:
            merged.append(t)
    return merged


_prepared = {}


def near_line(verts, tris, origin, u, radius):
    """The triangles that may meet lines parallel to u within radius of the line through origin."""
    key = id(tris)
    if key not in _prepared:  # centroid, bounding radius and corners of every triangle, once per mesh
        rows = []
        for t in tris:
            ps = [verts[x] for x in t]
            c = tuple((ps[0][k] + ps[1][k] + ps[2][k]) / 3 for k in range(3))
            reach = max(math.sqrt(dot(sub(p, c), sub(p, c))) for p in ps)
            rows.append((c[0], c[1], c[2], reach, ps))
        _prepared[key] = (tris, rows)
    out = []
    ox, oy, oz = origin
    ux, uy, uz = u
    for cx, cy, cz, reach, ps in _prepared[key][1]:
        dx, dy, dz = cx - ox, cy - oy, cz - oz
        along = dx * ux + dy * uy + dz * uz
        ex, ey, ez = dx - along * ux, dy - along * uy, dz - along * uz
        lim = radius + reach
        if ex * ex + ey * ey + ez * ez <= lim * lim:
            out.append(ps)
    return out


def unit(v):
    n = math.sqrt(dot(v, v))
    return (v[0] / n, v[1] / n, v[2] / n)


def hole_depths(piece, shell, holes):
    """Depth of each hole as printed, along its axis: from the shell's face (its first crossing
    past r0, where the hole starts in the air) to the piece's material at the bottom."""
    out = []
    for axis, r0, r1, radius, origin in holes:
        u = unit(axis)
        face_t = [t for t in line_crossings(near_line(*shell, origin, u, 0.01), origin, u) if t > r0]
        piece_t = line_crossings(near_line(*piece, origin, u, 0.01), origin, u)
        if not face_t:
            out.append(None)
            continue
        face = face_t[0]
        bottom = [t for t in piece_t if t > face + 1e-6]
        out.append(bottom[0] - face if bottom else None)
    return out


def core_hole_depths(core, surface, holes):
    """Depth of each core hole: from the core's surface (its last crossing below the hole's top
    r1) down to the rendered core's material (its last crossing below that face)."""
    out = []
    for axis, r0, r1, radius, origin in holes:
        u = unit(axis)
        face_t = [t for t in line_crossings(near_line(*surface, origin, u, 0.01), origin, u) if t < r1]
        if not face_t:
            out.append(None)
            continue
        face = face_t[-1]
        bottom = [t for t in line_crossings(near_line(*core, origin, u, 0.01), origin, u) if t < face - 1e-6]
        out.append(face - bottom[-1] if bottom else None)
    return out


def holes_in_stl(inside, holes):
    seen = 0
    for axis, r0, r1, radius, origin in holes:
        u = unit(axis)
        e1, e2 = perpendicular_basis(u)
        # halfway between the inner face (r0 lies inside it) and the bottom r1, nearer the bottom
        r = r1 - 0.35 * (r1 - r0)
        centre = tuple(origin[k] + u[k] * r for k in range(3))
        if inside(centre):
            continue  # material where the hole should be
        ring = 0
        for ang in (0.3, 1.9, 3.5, 5.1):
            d = radius + 1.5
            q = tuple(centre[k] + d * (math.cos(ang) * e1[k] + math.sin(ang) * e2[k]) for k in range(3))
            ring += inside(q)
        if ring >= 2:
            seen += 1
    return seen


# ------------------------------------------------------------------ main


def check(folder, min_across, quiet=False):
    mpath = os.path.join(folder, "manifest.json")
    manifest = {}
    if os.path.exists(mpath):
        with open(mpath) as f:
            manifest = json.load(f)
    by_name = {p["name"]: p for p in manifest.get("pieces", [])}
    stls = sorted(glob.glob(os.path.join(folder, "stl", "piece_*.stl")))
    names = sorted(set(by_name) | {os.path.basename(s)[:-4] for s in stls})
    rows, problems = [], []
    origin = (0.0, 0.0, 0.0)
    cfg = {}
    if os.path.exists(os.path.join(folder, "puzzle.json")):
        with open(os.path.join(folder, "puzzle.json")) as f:
            cfg = json.load(f)
    mcfg = cfg.get("magnets", {})
    # The magnet's height plus the hole's depth clearance: how deep below its face a hole must be.
    want_depth = float(mcfg.get("height", 4)) + float(mcfg.get("depth_clearance", 0.3))
    cache = {}

    def mesh(rel):
        if rel not in cache:
            path = os.path.join(folder, rel)
            cache[rel] = read_stl(path) if os.path.exists(path) else None
        return cache[rel]

    def shell():
        return mesh(os.path.join("mesh", "shell.stl"))
    for name in names:
        info = by_name.get(name, {})
        mag = info.get("magnets", {})
        printed = info.get("print", True)
        base = bool(mag.get("base", False))
        row = {"name": name, "print": printed, "base": base, "reasons": []}
        path = os.path.join(folder, "stl", name + ".stl")
        if not os.path.exists(path):
            row["reasons"].append("no STL")
            row["ok"] = not printed
            rows.append(row)
            if printed:
                problems.append("%s: no STL" % name)
            continue
        verts, tris = read_stl(path)
        row.update(topology(verts, tris))
        across, outer = size_across(verts, tris, origin) if tris else (0.0, 0.0)
        row["across_mm"] = across
        row["sherd_across_mm"] = info.get("size_across_mm")
        row["found"] = mag.get("found")
        row["placed"] = mag.get("placed")
        holes = scad_holes(os.path.join(folder, "scad", name + ".scad"))
        row["scad_holes"] = None if holes is None else len(holes)
        row["seen"] = None
        if holes and tris and row["boundary_edges"] == 0:
            row["seen"] = holes_in_stl(Inside(verts, tris), holes)
        row["depth_mm"] = None
        if holes and tris and shell():
            ds = hole_depths((verts, tris), shell(), holes)
            row["depth_mm"] = ds
            bad = [d for d in ds if d is None or d < want_depth - 0.05 or d > want_depth + 0.5]
            if bad:
                row["reasons"].append("hole depths %s mm, need %.1f to %.1f" % (
                    ", ".join("-" if d is None else "%.2f" % d for d in ds), want_depth, want_depth + 0.5))
        counts = [x for x in (row["found"], row["placed"], row["scad_holes"], row["seen"]) if x is not None]
        row["magnets"] = min(counts) if counts else 0
        if counts and len(set(counts)) > 1:
            row["reasons"].append("magnet counts disagree (found %s, placed %s, scad %s, in STL %s)"
                                  % (row["found"], row["placed"], row["scad_holes"], row["seen"]))
        r = row["reasons"]
        if not tris:
            r.append("empty STL")
        if row["components"] > 1:
            pv = row["part_volumes_mm3"]
            r.append("%d components (%s%s cm3)" % (row["components"], ", ".join("%.3g" % (v / 1000) for v in pv[:4]),
                                                   ", ..." if len(pv) > 4 else ""))
        if row["boundary_edges"]:
            r.append("%d boundary edges" % row["boundary_edges"])
        if row["nonmanifold_edges"]:
            r.append("%d non-manifold edges" % row["nonmanifold_edges"])
        if row["degenerate"]:
            r.append("%d degenerate triangles" % row["degenerate"])
        if across < min_across:
            r.append("%.1f mm across < %g" % (across, min_across))
        if not base and row["magnets"] == 0:
            r.append("0 magnets")
        hard = [x for x in r if not x.startswith("magnet counts disagree")]
        row["ok"] = not hard
        if printed and hard:
            problems.append("%s: %s" % (name, "; ".join(hard)))
        rows.append(row)
    cores = []
    for path in sorted(glob.glob(os.path.join(folder, "stl", "core*.stl"))):
        name = os.path.basename(path)[:-4]
        verts, tris = read_stl(path)
        row = {"name": name}
        row.update(topology(verts, tris))
        r = []
        if not tris:
            r.append("empty STL")
        if row["boundary_edges"]:
            r.append("%d boundary edges" % row["boundary_edges"])
        if row["nonmanifold_edges"]:
            r.append("%d non-manifold edges" % row["nonmanifold_edges"])
        if row["degenerate"]:
            r.append("%d degenerate triangles" % row["degenerate"])
        if name == "core" and mesh(os.path.join("mesh", "core_surface.stl")):
            holes = scad_holes(os.path.join(folder, "scad", "core.scad")) or []
            ds = core_hole_depths((verts, tris), mesh(os.path.join("mesh", "core_surface.stl")), holes)
            row["depth_mm"] = ds
            bad = [d for d in ds if d is None or d < want_depth - 0.05 or d > want_depth + 0.5]
            if bad:
                r.append("%d of %d hole depths outside %.1f to %.1f mm (%s)" % (
                    len(bad), len(ds), want_depth, want_depth + 0.5,
                    ", ".join("-" if d is None else "%.2f" % d for d in bad[:6])))
        row["reasons"], row["ok"] = list(r), not r
        if r:
            problems.append("%s: %s" % (name, "; ".join(r)))
        if row["components"] > 1:  # a section may fall into parts (ears, limbs): reported, not a failure
            row["reasons"].append("note: %d components" % row["components"])
        cores.append(row)
    notes = []
    piece_holes = sum((row.get("placed") or 0) for row in rows)
    core_holes = manifest.get("core_magnet_holes", {}).get("count")
    if core_holes is not None and core_holes != piece_holes:
        notes.append("core has %s magnet holes, the pieces %d" % (core_holes, piece_holes))
    if not cores and piece_holes:
        notes.append("%d piece magnet holes but no core to meet them" % piece_holes)
    printed = [row for row in rows if row["print"]]
    summary = {"folder": folder, "pieces": len(printed), "pieces_ok": sum(1 for row in printed if row["ok"]),
               "core_parts": len(cores), "core_ok": sum(1 for c in cores if c["ok"]), "problems": problems,
               "notes": notes, "rows": rows, "cores": cores}
    if not quiet:
        print_table(summary)
    return summary


def fmt(x, spec="%d"):
    return "-" if x is None else spec % x


def print_table(s):
    print("%-10s %5s %7s %4s %4s %4s %4s %9s %7s %7s %14s  %s" % (
        "piece", "print", "tris", "degn", "bnd", "nonm", "comp", "vol cm3", "across", "sherd", "mag f/p/scad/stl", "result"))
    for r in s["rows"]:
        mags = "%s/%s/%s/%s" % (fmt(r.get("found")), fmt(r.get("placed")), fmt(r.get("scad_holes")), fmt(r.get("seen")))
        res = "ok" if r["ok"] else "FAIL"
        if r.get("base"):
            res += " (base)"
        if r["reasons"]:
            res += ": " + "; ".join(r["reasons"])
        print("%-10s %5s %7s %4s %4s %4s %4s %9s %7s %7s %14s  %s" % (
            r["name"], "yes" if r["print"] else "no", fmt(r.get("triangles")), fmt(r.get("degenerate")),
            fmt(r.get("boundary_edges")), fmt(r.get("nonmanifold_edges")), fmt(r.get("components")),
            fmt(None if r.get("volume_mm3") is None else r["volume_mm3"] / 1000, "%.1f"),
            fmt(r.get("across_mm"), "%.1f"), fmt(r.get("sherd_across_mm"), "%.1f"), mags, res))
    for r in s["cores"]:
        print("%-16s %7d %4d %4d %4d %4d %9.1f  %s" % (
            r["name"], r["triangles"], r["degenerate"], r["boundary_edges"], r["nonmanifold_edges"],
            r["components"], r["volume_mm3"] / 1000, ("ok" if r["ok"] else "FAIL") + "".join("; " + x for x in r["reasons"])))
    for label, ds in (("pieces", [d for r in s["rows"] for d in (r.get("depth_mm") or [])]),
                      ("core", [d for r in s["cores"] for d in (r.get("depth_mm") or [])])):
        got = [d for d in ds if d is not None]
        if ds:
            print("hole depth below the face, %s: %s mm over %d holes%s" % (
                label, "%.2f to %.2f" % (min(got), max(got)) if got else "-", len(ds),
                "" if len(got) == len(ds) else " (%d not found)" % (len(ds) - len(got))))
    for n in s["notes"]:
        print("note: " + n)
    print("check_stls: %d of %d printed pieces pass; %d of %d core parts pass%s" % (
        s["pieces_ok"], s["pieces"], s["core_ok"], s["core_parts"], "" if not s["problems"] else " — FAIL"))


def main():
    ap = argparse.ArgumentParser(description="Independent checks of sherd's STLs in an output folder")
    ap.add_argument("folder")
    ap.add_argument("--json", help="write the summary here")
    ap.add_argument("--min-across", type=float, default=50.8)
    ap.add_argument("--quiet", action="store_true")
    a = ap.parse_args()
    s = check(a.folder, a.min_across, a.quiet)
    if a.json:
        with open(a.json, "w") as f:
            json.dump(s, f, indent=1)
    if s["pieces"] == 0:
        print("check_stls: %s: no pieces" % a.folder, file=sys.stderr)
        sys.exit(2)
    sys.exit(1 if s["problems"] else 0)


if __name__ == "__main__":
    main()
