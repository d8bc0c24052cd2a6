"""puzzle.glb read without sherd or assimp: the GLB container, its glTF JSON and its buffers.
Checks one node per printed part (manifest.json), named as its STL, with its extras, that
each piece's triangles lie where its STL lies and the core's sections where the core is
(the puzzle frame, mm).
  check_glb.py OUT"""
import json, os, struct, sys

out = sys.argv[1]
data = open(os.path.join(out, "puzzle.glb"), "rb").read()
magic, version, length = struct.unpack("<4sII", data[:12])
assert magic == b"glTF" and version == 2 and length == len(data), (magic, version, length, len(data))
chunks, at = {}, 12
while at < len(data):
    n, kind = struct.unpack("<I4s", data[at:at + 8])
    chunks[kind] = data[at + 8:at + 8 + n]
    at += 8 + n
doc = json.loads(chunks[b"JSON"])
binary = chunks[b"BIN\0"]
assert doc["asset"]["version"] == "2.0"

def accessor(i):
    a = doc["accessors"][i]
    v = doc["bufferViews"][a["bufferView"]]
    fmt = {5126: "f", 5125: "I", 5123: "H"}[a["componentType"]]
    width = {"SCALAR": 1, "VEC3": 3}[a["type"]]
    start = v.get("byteOffset", 0) + a.get("byteOffset", 0)
    count = a["count"] * width
    return struct.unpack_from("<%d%s" % (count, fmt), binary, start)

def stl_box(path):
    raw = open(path, "rb").read()
    n = struct.unpack("<I", raw[80:84])[0]
    lo, hi = [1e30] * 3, [-1e30] * 3
    for i in range(n):
        f = struct.unpack_from("<12f", raw, 84 + 50 * i)
        for k in range(3):
            for c in range(3):
                lo[c] = min(lo[c], f[3 + 3 * k + c]); hi[c] = max(hi[c], f[3 + 3 * k + c])
    return lo, hi

m = json.load(open(os.path.join(out, "manifest.json")))
printed = [p["name"] for p in m["pieces"] if p["print"]]
core = [c["name"] for c in m.get("core", [])]
sections = [c for c in core if "section" in c]
printed += sections or core
nodes = {n.get("name"): n for n in doc["nodes"]}
meshed = [n["name"] for n in doc["nodes"] if "mesh" in n]
assert sorted(meshed) == sorted(printed), ("nodes with a mesh", meshed, "printed parts", printed)
triangles = 0
for name in printed:
    node = nodes[name]
    x = node["extras"]
    prim = doc["meshes"][node["mesh"]]["primitives"][0]
    idx = accessor(prim["indices"])
    pos = accessor(prim["attributes"]["POSITION"])
    triangles += len(idx) // 3
    assert len(idx) % 3 == 0 and max(idx) < len(pos) // 3, name
    if name.startswith("piece_"):
        assert x["kind"] == "piece" and x["number"] == name[6:], x
        assert isinstance(x["base"], bool) and isinstance(x["magnets"], list), x
        assert x["stl"] == "stl/%s.stl" % name, x
        # The piece where its STL is (a section lies as printed, so only pieces are compared).
        lo, hi = stl_box(os.path.join(out, x["stl"]))
        for c in range(3):
            vals = pos[c::3]
            span = hi[c] - lo[c]
            assert abs(min(vals) - lo[c]) < 0.05 * span + 1 and abs(max(vals) - hi[c]) < 0.05 * span + 1, (name, c)
        base = next(p for p in m["pieces"] if p["name"] == name)["magnets"]["base"]
        assert x["base"] == base, (name, x["base"], base)
        if not base:
            assert len(x["magnets"]) == next(p for p in m["pieces"] if p["name"] == name)["magnets"]["placed"], name
# The sections, turned back from their print layout, fill the box of the whole core.
if sections and "core" in core:
    lo, hi = stl_box(os.path.join(out, "stl", "core.stl"))
    vals = [accessor(doc["meshes"][nodes[s]["mesh"]]["primitives"][0]["attributes"]["POSITION"]) for s in sections]
    for c in range(3):
        got_lo = min(min(v[c::3]) for v in vals); got_hi = max(max(v[c::3]) for v in vals)
        span = hi[c] - lo[c]
        assert abs(got_lo - lo[c]) < 0.03 * span and abs(got_hi - hi[c]) < 0.03 * span, ("sections not in place", c, got_lo, got_hi, lo[c], hi[c])
assert triangles <= 300000, triangles
print("check_glb: %d nodes, one per printed part (%s), %d triangles, %.1f MB" %
      (len(printed), ", ".join(printed), triangles, len(data) / 1e6))
