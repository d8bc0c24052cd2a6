#!/usr/bin/env python3
"""Compares two index.json files of `sherd batch` (e.g. a local run and a Slurm run of one
collection): the same puzzles, each with the same status and the same checksum for every
STL (pieces and core sections). Times, hosts and paths may differ.

    python3 scripts/batch/compare_index.py A/index.json B/index.json

Prints one line per difference and exits 1 if there is any; else one summary line.
"""
import json
import sys


def rows(path):
    with open(path) as f:
        index = json.load(f)
    return {r["name"]: r for r in index["puzzles"]}


def main():
    if len(sys.argv) != 3:
        print(__doc__.strip().splitlines()[3].strip(), file=sys.stderr)
        return 2
    a, b = rows(sys.argv[1]), rows(sys.argv[2])
    diffs = []
    for name in sorted(set(a) | set(b)):
        if name not in a or name not in b:
            diffs.append("%s: only in %s" % (name, sys.argv[1] if name in a else sys.argv[2]))
            continue
        ra, rb = a[name], b[name]
        if ra["status"] != rb["status"]:
            diffs.append("%s: status %s vs %s" % (name, ra["status"], rb["status"]))
        ca, cb = ra.get("checksums", {}), rb.get("checksums", {})
        for part in ("pieces", "core"):
            pa, pb = ca.get(part, {}), cb.get(part, {})
            for stl in sorted(set(pa) | set(pb)):
                if pa.get(stl) != pb.get(stl):
                    diffs.append("%s: %s %s vs %s" % (name, stl, pa.get(stl, "missing"), pb.get(stl, "missing")))
    for d in diffs:
        print("compare: " + d)
    if diffs:
        return 1
    stls = sum(len(r.get("checksums", {}).get(p, {})) for r in a.values() for p in ("pieces", "core"))
    statuses = {}
    for r in a.values():
        statuses[r["status"]] = statuses.get(r["status"], 0) + 1
    print("compare: the same %d puzzles (%s), the same checksums of %d STLs" % (
        len(a), ", ".join("%d %s" % (n, s) for s, n in sorted(statuses.items())), stls))
    return 0


if __name__ == "__main__":
    sys.exit(main())
