"""Small mesh reader/writer and topology statistics for the scan corpus (python3 stdlib only).

Reads OFF (also COFF/NOFF, polygons fan-triangulated), ASCII/binary PLY (vertex + face
elements), OBJ (v/f), binary/ASCII STL; writes OFF, OBJ and binary STL. Used by collect.py
to extract and derive the scans and to report their triangles and defects.
"""
import gzip
import math
import struct


def _tokens(text):
    for line in text.splitlines():
        line = line.split("#", 1)[0]
        for t in line.split():
            yield t


def read_off_text(text):
    tok = _tokens(text)
    head = next(tok)
    if not head.endswith("OFF"):
        raise ValueError("not an OFF file")
    has_colour = head.startswith("C")
    has_normal = "N" in head[:-3]
    nv, nf, _ = int(next(tok)), int(next(tok)), int(next(tok))
    # per-vertex extra values (colour/normal) are skipped by counting tokens per line instead
    lines = [l.split("#", 1)[0].split() for l in text.splitlines()]
    lines = [l for l in lines if l]
    i = 0
    # header may be "OFF" alone then counts on the next line, or "OFF nv nf ne"
    if len(lines[0]) >= 4:
        i = 1
    else:
        i = 2
    verts = []
    for k in range(nv):
        l = lines[i + k]
        verts.append((float(l[0]), float(l[1]), float(l[2])))
    i += nv
    tris = []
    for k in range(nf):
        l = lines[i + k]
        n = int(l[0])
        idx = [int(x) for x in l[1:1 + n]]
        for j in range(1, n - 1):
            tris.append((idx[0], idx[j], idx[j + 1]))
    return verts, tris


def read_ply_bytes(data):
    end = data.index(b"end_header")
    end = data.index(b"\n", end) + 1
    header = data[:end].decode("ascii", "replace").splitlines()
    fmt = None
    elements = []
    for line in header:
        w = line.split()
        if not w:
            continue
        if w[0] == "format":
            fmt = w[1]
        elif w[0] == "element":
            elements.append([w[1], int(w[2]), []])
        elif w[0] == "property":
            elements[-1][2].append(w[1:])
    tmap = {"char": "b", "int8": "b", "uchar": "B", "uint8": "B", "short": "h", "int16": "h",
            "ushort": "H", "uint16": "H", "int": "i", "int32": "i", "uint": "I", "uint32": "I",
            "float": "f", "float32": "f", "double": "d", "float64": "d"}
    verts, tris = [], []
    body = data[end:]
    if fmt == "ascii":
        tok = iter(body.decode("ascii", "replace").split())
        for name, count, props in elements:
            for _ in range(count):
                vals = {}
                for p in props:
                    if p[0] == "list":
                        n = int(next(tok))
                        vals[p[-1]] = [int(next(tok)) for _ in range(n)]
                    else:
                        vals[p[-1]] = float(next(tok))
                if name == "vertex":
                    verts.append((vals["x"], vals["y"], vals["z"]))
                elif name == "face":
                    idx = vals.get("vertex_indices", vals.get("vertex_index"))
                    for j in range(1, len(idx) - 1):
                        tris.append((idx[0], idx[j], idx[j + 1]))
        return verts, tris
    bo = "<" if fmt == "binary_little_endian" else ">"
    off = 0
    for name, count, props in elements:
        if all(p[0] != "list" for p in props):
            st = struct.Struct(bo + "".join(tmap[p[0]] for p in props))
            names = [p[-1] for p in props]
            for k in range(count):
                rec = st.unpack_from(body, off)
                off += st.size
                if name == "vertex":
                    d = dict(zip(names, rec))
                    verts.append((d["x"], d["y"], d["z"]))
        else:
            for k in range(count):
                idx = None
                for p in props:
                    if p[0] == "list":
                        cs = struct.Struct(bo + tmap[p[1]])
                        n = cs.unpack_from(body, off)[0]
                        off += cs.size
                        isz = struct.calcsize(tmap[p[2]])
                        vals = struct.unpack_from(bo + tmap[p[2]] * n, body, off)
                        off += isz * n
                        if p[-1] in ("vertex_indices", "vertex_index"):
                            idx = vals
                    else:
                        off += struct.calcsize(tmap[p[0]])
                if name == "face" and idx:
                    for j in range(1, len(idx) - 1):
                        tris.append((idx[0], idx[j], idx[j + 1]))
    return verts, tris


def read_obj_text(text):
    verts, tris = [], []
    for line in text.splitlines():
        w = line.split()
        if not w:
            continue
        if w[0] == "v":
            verts.append((float(w[1]), float(w[2]), float(w[3])))
        elif w[0] == "f":
            idx = [int(x.split("/")[0]) for x in w[1:]]
            idx = [i - 1 if i > 0 else len(verts) + i for i in idx]
            for j in range(1, len(idx) - 1):
                tris.append((idx[0], idx[j], idx[j + 1]))
    return verts, tris


def read_stl_bytes(data):
    """Binary or ASCII STL, vertices welded by exact position."""
    tri_pts = []
    is_binary = len(data) >= 84 and 84 + 50 * struct.unpack_from("<I", data, 80)[0] == len(data)
    if is_binary:
        n = struct.unpack_from("<I", data, 80)[0]
        for rec in struct.iter_unpack("<12fH", data[84:84 + 50 * n]):
            tri_pts.append((rec[3:6], rec[6:9], rec[9:12]))
    else:
        cur = []
        for line in data.decode("ascii", "replace").splitlines():
            w = line.split()
            if w and w[0] == "vertex":
                cur.append((float(w[1]), float(w[2]), float(w[3])))
                if len(cur) == 3:
                    tri_pts.append(tuple(cur))
                    cur = []
    index, verts, tris = {}, [], []
    for t in tri_pts:
        ids = []
        for p in t:
            p = tuple(p)
            if p not in index:
                index[p] = len(verts)
                verts.append(p)
            ids.append(index[p])
        tris.append(tuple(ids))
    return verts, tris


def read_md2_bytes(data):
    """A Quake II model (MD2): its first frame's vertices (bytes scaled and translated) and its
    triangles, indices as stored."""
    head = struct.unpack_from("<4s16i", data, 0)
    if head[0] != b"IDP2" or head[1] != 8:
        raise ValueError("not an MD2 (version 8) file")
    nverts, ntris, nframes = head[6], head[8], head[10]
    ofs_tris, ofs_frames = head[13], head[14]
    if nframes < 1:
        raise ValueError("MD2 file without frames")
    scale = struct.unpack_from("<3f", data, ofs_frames)
    move = struct.unpack_from("<3f", data, ofs_frames + 12)
    verts = []
    for i in range(nverts):
        b = struct.unpack_from("<3B", data, ofs_frames + 40 + 4 * i)
        verts.append(tuple(b[k] * scale[k] + move[k] for k in range(3)))
    tris = [struct.unpack_from("<3H", data, ofs_tris + 12 * i) for i in range(ntris)]
    return verts, tris


def read_mesh(path, data=None):
    if data is None:
        with open(path, "rb") as f:
            data = f.read()
    if path.endswith(".gz"):
        data = gzip.decompress(data)
        path = path[:-3]
    ext = path.rsplit(".", 1)[-1].lower()
    if ext == "off":
        return read_off_text(data.decode("ascii", "replace"))
    if ext == "ply":
        return read_ply_bytes(data)
    if ext == "obj":
        return read_obj_text(data.decode("ascii", "replace"))
    if ext == "stl":
        return read_stl_bytes(data)
    if ext == "md2":
        return read_md2_bytes(data)
    raise ValueError("unknown mesh format: " + path)


def write_off(path, verts, tris, comment=None):
    with open(path, "w") as f:
        f.write("OFF\n")
        if comment:
            for line in comment.splitlines():
                f.write("# " + line + "\n")
        f.write("%d %d 0\n" % (len(verts), len(tris)))
        for v in verts:
            f.write("%.9g %.9g %.9g\n" % v)
        for t in tris:
            f.write("3 %d %d %d\n" % t)


def write_obj(path, verts, tris, comment=None):
    with open(path, "w") as f:
        if comment:
            for line in comment.splitlines():
                f.write("# " + line + "\n")
        for v in verts:
            f.write("v %.9g %.9g %.9g\n" % v)
        for t in tris:
            f.write("f %d %d %d\n" % (t[0] + 1, t[1] + 1, t[2] + 1))


def write_stl(path, verts, tris, header=b"sherd scan corpus"):
    with open(path, "wb") as f:
        f.write(header[:80].ljust(80, b" "))
        f.write(struct.pack("<I", len(tris)))
        for a, b, c in tris:
            pa, pb, pc = verts[a], verts[b], verts[c]
            n = _normal(pa, pb, pc)
            f.write(struct.pack("<12fH", *n, *pa, *pb, *pc, 0))


def _normal(a, b, c):
    u = (b[0] - a[0], b[1] - a[1], b[2] - a[2])
    v = (c[0] - a[0], c[1] - a[1], c[2] - a[2])
    n = (u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0])
    l = math.sqrt(n[0] ** 2 + n[1] ** 2 + n[2] ** 2)
    return (0.0, 0.0, 0.0) if l == 0 else (n[0] / l, n[1] / l, n[2] / l)


def signed_volume(verts, tris):
    s = 0.0
    for a, b, c in tris:
        pa, pb, pc = verts[a], verts[b], verts[c]
        s += (pa[0] * (pb[1] * pc[2] - pb[2] * pc[1]) - pa[1] * (pb[0] * pc[2] - pb[2] * pc[0])
              + pa[2] * (pb[0] * pc[1] - pb[1] * pc[0]))
    return s / 6.0


def bbox(verts):
    lo = [min(v[i] for v in verts) for i in range(3)]
    hi = [max(v[i] for v in verts) for i in range(3)]
    return lo, hi


def winding_number(verts, tris, p):
    """Generalized winding number of point p (van Oosterom-Strackee solid angles / 4 pi)."""
    total = 0.0
    for a, b, c in tris:
        A = [verts[a][i] - p[i] for i in range(3)]
        B = [verts[b][i] - p[i] for i in range(3)]
        C = [verts[c][i] - p[i] for i in range(3)]
        la, lb, lc = (math.sqrt(sum(x * x for x in V)) for V in (A, B, C))
        det = (A[0] * (B[1] * C[2] - B[2] * C[1]) - A[1] * (B[0] * C[2] - B[2] * C[0])
               + A[2] * (B[0] * C[1] - B[1] * C[0]))
        dot = lambda U, V: U[0] * V[0] + U[1] * V[1] + U[2] * V[2]
        den = la * lb * lc + dot(A, B) * lc + dot(B, C) * la + dot(C, A) * lb
        total += 2.0 * math.atan2(det, den)
    return total / (4.0 * math.pi)


def topology(verts, tris):
    """Edge, boundary-loop and component statistics of an indexed triangle mesh."""
    edges = {}
    directed = {}
    degenerate = 0
    for t in tris:
        a, b, c = t
        if a == b or b == c or a == c or _area2(verts, t) == 0.0:
            degenerate += 1
        for u, v in ((a, b), (b, c), (c, a)):
            k = (u, v) if u < v else (v, u)
            edges[k] = edges.get(k, 0) + 1
            directed[(u, v)] = directed.get((u, v), 0) + 1
    boundary = [k for k, n in edges.items() if n == 1]
    nonmanifold = sum(1 for n in edges.values() if n > 2)
    # inconsistently oriented interior edges: both triangles traverse it the same way
    misoriented = sum(1 for (u, v), n in directed.items() if n >= 1 and u < v and directed.get((v, u), 0) == 0
                      and edges[(u, v)] == 2)
    # boundary loops (vertices of boundary edges joined)
    parent = {}

    def find(x):
        while parent.get(x, x) != x:
            parent[x] = parent.get(parent[x], parent[x])
            x = parent[x]
        return x

    def union(x, y):
        rx, ry = find(x), find(y)
        if rx != ry:
            parent[rx] = ry

    for u, v in boundary:
        union(u, v)
    loop_sizes = {}
    for u, v in boundary:
        r = find(u)
        loop_sizes[r] = loop_sizes.get(r, 0) + 1
    # components by shared vertices
    parent.clear()
    for a, b, c in tris:
        union(a, b)
        union(b, c)
    comps = len({find(t[0]) for t in tris})
    used = {i for t in tris for i in t}
    return {
        "vertices": len(verts), "triangles": len(tris), "degenerate": degenerate,
        "boundary_edges": len(boundary), "nonmanifold_edges": nonmanifold,
        "misoriented_edges": misoriented,
        "boundary_loops": sorted(loop_sizes.values(), reverse=True),
        "components": comps, "unused_vertices": len(verts) - len(used),
    }


def surface_area(verts, tris):
    """The summed area of the triangles."""
    return sum(0.5 * math.sqrt(_area2(verts, t)) for t in tris)


def _area2(verts, t):
    a, b, c = (verts[i] for i in t)
    n = _normal_raw(a, b, c)
    return n[0] ** 2 + n[1] ** 2 + n[2] ** 2


def _normal_raw(a, b, c):
    u = (b[0] - a[0], b[1] - a[1], b[2] - a[2])
    v = (c[0] - a[0], c[1] - a[1], c[2] - a[2])
    return (u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0])
