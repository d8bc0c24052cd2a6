#!/usr/bin/env bash
# End-to-end for the two finishing options, on a solidified urn (open outer
# wall, shell.mode solidify, 8 pieces, 3000 triangles) rendered with the
# default engine, three times into fresh folders:
#   plain: neither option, the reference core;
#   fuse:  base.pieces 2, base.fuse true: the two base pieces are part of the
#          core (sherd_core unions outer.stl ∩ each base piece's sector);
#   guide: finish.guide_lines true: grooves cut into the core along every
#          fragment edge.
# The STLs are checked in Python, independently of sherd: the cores must be
# closed (every edge in exactly two triangles, once each way), the fused core
# must hold the base pieces' volume, the grooved core must hold less than the
# plain one, and `sherd verify` must pass (manifest.json "ok").
# Every failed check is printed; the script fails if any did.
#   e2e_finishing.sh SHERD WORKDIR
set -uo pipefail
sherd=$1 work=$2
root=$(cd "$(dirname "$0")/../.." && pwd)
rm -rf "$work"; mkdir -p "$work"
run() {  # run NAME EXTRA-JSON: build a puzzle into $work/NAME; its exit code in $work/NAME.rc
  cat > "$work/$1.json" <<JSON
{ "name": "scan", "input": "$root/examples/saltdean-urn/profile.json", "output": "$work/$1",
  "mesh": { "triangles": 3000, "surface": "outer" }, "shell": { "mode": "solidify", "voxel": 3 },
  "pattern": { "pieces": 8, "seed": 2 }, "render": { "jobs": 2 } $2 }
JSON
  "$sherd" build "$work/$1.json" 2> "$work/$1.log"
  echo $? > "$work/$1.rc"
}
# The defaults have a base (7 of 16) and guide lines: each run sets both, so that
# the cores differ by the one option under test.
run plain ', "base": { "pieces": 0 }, "finish": { "guide_lines": false }'
run fuse ', "base": { "pieces": 2, "fuse": true }, "finish": { "guide_lines": false }'
run guide ', "base": { "pieces": 0 }, "finish": { "guide_lines": true }'
python3 - "$work" <<'PY'
import collections, json, os, struct, sys
work = sys.argv[1]
failed = []
def check(ok, what):
    print(("ok:   " if ok else "FAIL: ") + what)
    if not ok: failed.append(what)

def triangles(path):
    data = open(path, "rb").read()
    if data[:5] == b"solid" and b"facet" in data[:400]:
        vs = [tuple(map(float, l.split()[1:4])) for l in data.decode().splitlines() if l.strip().startswith("vertex")]
        return [tuple(vs[i:i+3]) for i in range(0, len(vs), 3)]
    n = struct.unpack("<I", data[80:84])[0]
    return [(f[3:6], f[6:9], f[9:12]) for f in (struct.unpack("<12f", data[84+50*i:84+50*i+48]) for i in range(n))]

def solid(path):
    """Triangles, volume, edges not in exactly two triangles, edges used twice the same way, components."""
    tris = triangles(path)
    index = {}
    faces = [tuple(index.setdefault(v, len(index)) for v in t) for t in tris]
    faces = [f for f in faces if len(set(f)) == 3]  # zero-area slivers have no edges to share
    undirected, directed = collections.Counter(), collections.Counter()
    for a, b, c in faces:
        for e in ((a, b), (b, c), (c, a)):
            undirected[frozenset(e)] += 1
            directed[e] += 1
    parent = list(range(len(index)))
    def root(x):
        while parent[x] != x:
            parent[x] = parent[parent[x]]; x = parent[x]
        return x
    for a, b, c in faces:
        parent[root(a)] = root(b); parent[root(b)] = root(c)
    det = lambda a, b, c: (a[0]*(b[1]*c[2]-b[2]*c[1]) - a[1]*(b[0]*c[2]-b[2]*c[0]) + a[2]*(b[0]*c[1]-b[1]*c[0]))
    return {"triangles": len(tris), "volume": sum(det(*t) for t in tris) / 6,
            "bad_edges": sum(1 for k in undirected.values() if k != 2),
            "misoriented": sum(1 for k in directed.values() if k != 1),
            "components": len({root(a) for a, _, _ in faces})}

def closed(s):
    return s["bad_edges"] == 0 and s["misoriented"] == 0

def run(name):
    out = os.path.join(work, name)
    rc = int(open(out + ".rc").read())
    m = json.load(open(os.path.join(out, "manifest.json"))) if os.path.exists(os.path.join(out, "manifest.json")) else None
    core = solid(os.path.join(out, "stl/core.stl")) if os.path.exists(os.path.join(out, "stl/core.stl")) else None
    print(f"{name}: sherd build exit {rc}; core.stl {core}")
    return out, rc, m, core

def summary(m):
    bad = [c["name"] + ": " + "; ".join(c["problems"]) for c in m["core"] if not c["ok"]]
    return "; ".join(m["problems"] + bad)[:400]

# The reference: the plain core.
out, rc, plain, core0 = run("plain")
check(rc == 0 and plain is not None and plain["ok"], "plain: sherd build and verify pass")
check(core0 is not None and closed(core0) and core0["components"] == 1, "plain: core.stl is closed, one part")
if core0 is None: sys.exit("plain: no core.stl; nothing to compare with")
V0 = core0["volume"]

# base.fuse: the base pieces become part of the core.
out, rc, m, core = run("fuse")
if m is None or core is None:
    check(False, "fuse: sherd build wrote manifest.json and stl/core.stl")
else:
    base = [p for p in m["pieces"] if p["magnets"]["base"]]
    check(len(base) == 2 and all(p["magnets"]["placed"] == 0 for p in base), "fuse: 2 base pieces, no magnets in them")
    check(all(not p["print"] for p in base) and all(p["print"] for p in m["pieces"] if not p["magnets"]["base"]),
          "fuse: manifest.json says not to print the fused base pieces, and to print every other piece")
    check(rc == 0 and m["ok"], "fuse: sherd verify passes: " + summary(m))
    # Failed when the core imported the piece STLs and filled the gap under them with inner ∩ sector
    # (1460 non-manifold edges where the two met face to face).
    check(closed(core), f"fuse: the fused core.stl is closed ({core['bad_edges']} edges not in two triangles, "
                        f"{core['misoriented']} misoriented, {core['components']} parts)")
    base_volume = sum(solid(os.path.join(out, p["stl"]))["volume"] for p in base)
    gained = core["volume"] - V0
    print(f"fuse: core {core['volume']:.0f} mm³ - plain core {V0:.0f} mm³ = {gained:.0f} mm³; "
          f"base pieces {base_volume:.0f} mm³ ({gained / base_volume:.3f} of them)")
    # Failed when the core imported the piece STLs before they were rendered (it gained only the
    # gap filler, ~27000 mm³). The pieces plus the clearance gap under them: 1 to 1.15 times the pieces.
    check(base_volume * 0.99 <= gained <= base_volume * 1.15,
          "fuse: the core holds the base pieces (core gained 0.99 to 1.15 times their volume)")
    log = open(os.path.join(out, "logs/core.log")).read()
    check("Can't open import file" not in log, "fuse: core render found every file it imports (logs/core.log)")

# finish.guide_lines: grooves remove a little material.
out, rc, m, core = run("guide")
if m is None or core is None:
    check(False, "guide: sherd build wrote manifest.json and stl/core.stl")
else:
    check(rc == 0 and m["ok"], "guide: sherd verify passes: " + summary(m))
    # Failed before guide_line_grooves overlapped its boxes (136 edges in four triangles where boxes touched).
    check(closed(core), f"guide: the grooved core.stl is closed ({core['bad_edges']} edges not in two triangles, "
                        f"{core['misoriented']} misoriented, {core['components']} parts)")
    removed = V0 - core["volume"]
    print(f"guide: plain core {V0:.0f} mm³ - grooved core {core['volume']:.0f} mm³ = {removed:.0f} mm³ removed")
    # Shallow grooves (1 x 0.6 mm) along ~1-3 m of fragment edges: some hundreds to a few thousand mm³.
    check(100 < removed < 0.01 * V0, "guide: grooves removed material (100 mm³ to 1 % of the core)")

if failed:
    sys.exit(f"{len(failed)} check(s) failed: " + " | ".join(failed))
print("finishing ok")
PY
