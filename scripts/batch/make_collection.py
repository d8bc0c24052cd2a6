#!/usr/bin/env python3
"""Makes a collection for `sherd batch` from the real-scan corpus (tests/corpus/corpus.json,
scans that installed Debian and npm packages ship, nothing downloaded) and, optionally, the
procedural urn, with a collection.json: each scan's corpus fields (mesh.up), the defaults
given, and one variant per piece count.

    python3 scripts/batch/make_collection.py DIR --scans bunny,head [--urn 2000 --sherd PATH]
        [--variants 4,6,9] [--candidates 60] [--broken kitten-520-points] [--defaults JSON]

--urn N: also urn.stl, the bundled urn at N triangles (made with `sherd urn`).
--broken NAME: a corpus scan made to fail: a point cloud (e.g. kitten-520-points) cut to its first 50
points, too few for any surface; the batch must record its one-line reason and go on.
"""
import argparse
import json
import os
import shutil
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.abspath(os.path.join(HERE, "..", ".."))


def cut_points(path, keep):
    """Rewrites the points-only OFF file at path with its first `keep` points (sherd needs 100)."""
    with open(path) as f:
        words = [w for line in f for w in line.split("#")[0].split()]
    if not words or words[0] != "OFF" or int(words[2]) != 0:
        sys.exit("make_collection: --broken %s: not a points-only OFF file" % path)
    n = min(int(words[1]), keep)
    xyz = words[4:4 + 3 * n]
    with open(path, "w") as f:
        f.write("OFF\n%d 0 0\n" % n)
        for i in range(n):
            f.write(" ".join(xyz[3 * i:3 * i + 3]) + "\n")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("dir")
    ap.add_argument("--scans", default="bunny,head")
    ap.add_argument("--broken", default="")
    ap.add_argument("--urn", type=int, default=0)
    ap.add_argument("--sherd", default=os.path.join(ROOT, "build", "src", "app", "sherd"))
    ap.add_argument("--variants", default="")
    ap.add_argument("--candidates", type=int, default=0)
    ap.add_argument("--defaults", default="{}", help="more defaults, as JSON")
    a = ap.parse_args()

    names = [n for n in a.scans.split(",") + a.broken.split(",") if n]
    work = os.path.join(a.dir, ".corpus")
    os.makedirs(a.dir, exist_ok=True)
    if names:
        subprocess.run([sys.executable, os.path.join(ROOT, "scripts", "scan-corpus", "collect.py"),
                        "--out", work, "--only", ",".join(names)], check=True, stdout=subprocess.DEVNULL)
    with open(os.path.join(ROOT, "tests", "corpus", "corpus.json")) as f:
        corpus = {s["name"]: s for s in json.load(f)["scans"]}
    made = {}
    if names:
        with open(os.path.join(work, "scans", "index.json")) as f:
            made = json.load(f)
    scans = {}
    broken = [n for n in a.broken.split(",") if n]
    for n in names:
        dest = os.path.join(a.dir, made[n]["file"])
        shutil.copy2(os.path.join(work, "scans", made[n]["file"]), dest)
        scans[n] = corpus[n]["puzzle"]
        if n in broken:
            cut_points(dest, 50)
    if a.urn:
        scans["urn"] = {"mesh": {"height": 300}}  # its 10 mm wall, kept as the shell: full size
        subprocess.run([a.sherd, "urn", os.path.join(ROOT, "examples", "saltdean-urn", "profile.json"),
                        "-o", os.path.join(a.dir, "urn.stl"), "-t", str(a.urn)], check=True,
                       stdout=subprocess.DEVNULL)
    shutil.rmtree(work, ignore_errors=True)
    spec = {"about": "made by scripts/batch/make_collection.py from tests/corpus/corpus.json",
            "scans": scans}
    defaults = {}
    if a.candidates:
        defaults["search"] = {"candidates": a.candidates}
    defaults.update(json.loads(a.defaults))
    if defaults:
        spec["defaults"] = defaults
    if a.variants:
        spec["variants"] = [{"name": v, "pattern": {"pieces": int(v)}} for v in a.variants.split(",")]
    with open(os.path.join(a.dir, "collection.json"), "w") as f:
        json.dump(spec, f, indent=2)
        f.write("\n")
    print("make_collection: %s: %d scans%s" % (a.dir, len(names) + (1 if a.urn else 0),
                                                ", variants " + a.variants if a.variants else ""))


if __name__ == "__main__":
    sys.exit(main())
