#!/usr/bin/env python3
"""Tests of scripts/scan-corpus/check_stls.py on made-up output folders (python3 stdlib only):
it must read binary and ASCII STL, measure the size across as sherd defines it, and fail on
each defect it gates (parts, open or non-manifold edges, degenerate triangles, narrow, no magnets)."""
import json
import os
import struct
import subprocess
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "scripts", "scan-corpus"))
import check_stls  # noqa: E402

CHECKER = os.path.join(HERE, "..", "..", "scripts", "scan-corpus", "check_stls.py")


def box(lo, hi):
    x0, y0, z0 = lo
    x1, y1, z1 = hi
    v = [(x0, y0, z0), (x1, y0, z0), (x1, y1, z0), (x0, y1, z0), (x0, y0, z1), (x1, y0, z1), (x1, y1, z1), (x0, y1, z1)]
    f = [(0, 2, 1), (0, 3, 2), (4, 5, 6), (4, 6, 7), (0, 1, 5), (0, 5, 4), (1, 2, 6), (1, 6, 5), (2, 3, 7), (2, 7, 6),
         (3, 0, 4), (3, 4, 7)]
    return [tuple(v[i] for i in t) for t in f]


def write_binary(path, tris):
    with open(path, "wb") as f:
        f.write(b"test".ljust(80, b" ") + struct.pack("<I", len(tris)))
        for t in tris:
            f.write(struct.pack("<12fH", 0, 0, 0, *t[0], *t[1], *t[2], 0))


def write_ascii(path, tris):
    with open(path, "w") as f:
        f.write("solid t\n")
        for t in tris:
            f.write(" facet normal 0 0 0\n  outer loop\n")
            for p in t:
                f.write("   vertex %r %r %r\n" % p)
            f.write("  endloop\n endfacet\n")
        f.write("endsolid t\n")


class CheckStls(unittest.TestCase):
    def folder(self, pieces, base=()):
        d = tempfile.mkdtemp(prefix="check_stls_")
        os.makedirs(os.path.join(d, "stl"))
        manifest = {"pieces": []}
        for i, (tris, magnets, ascii_stl) in enumerate(pieces, 1):
            name = "piece_%02d" % i
            (write_ascii if ascii_stl else write_binary)(os.path.join(d, "stl", name + ".stl"), tris)
            manifest["pieces"].append({"name": name, "print": True, "stl": "stl/%s.stl" % name,
                                       "magnets": {"base": i in base, "found": magnets, "placed": magnets}})
        with open(os.path.join(d, "manifest.json"), "w") as f:
            json.dump(manifest, f)
        return d

    def run_checker(self, d):
        return subprocess.run([sys.executable, CHECKER, d], capture_output=True, text=True)

    def test_good_pieces_pass_binary_and_ascii(self):
        d = self.folder([(box((-30, -30, 100), (30, 30, 130)), 1, False),
                         (box((-30, -30, 100), (30, 30, 130)), 2, True)])
        s = check_stls.check(d, 50.8, quiet=True)
        self.assertEqual(s["problems"], [])
        for row in s["rows"]:
            self.assertEqual((row["triangles"], row["components"], row["boundary_edges"]), (12, 1, 0))
            self.assertAlmostEqual(row["across_mm"], 60.0, places=4)
            self.assertAlmostEqual(row["volume_mm3"], 60 * 60 * 30, places=1)
        self.assertEqual(self.run_checker(d).returncode, 0)

    def test_size_across_is_the_narrowest_width_seen_from_o(self):
        # 100 x 55 flat-on seen from O (above): 55 across, not 100
        d = self.folder([(box((-50, -27.5, 200), (50, 27.5, 210)), 1, False)])
        self.assertAlmostEqual(check_stls.check(d, 50.8, quiet=True)["rows"][0]["across_mm"], 55.0, places=4)

    def test_each_defect_fails(self):
        cube = box((-30, -30, 100), (30, 30, 130))
        cases = {
            "2 components": cube + box((100, 100, 100), (160, 160, 130)),
            "boundary edges": cube[:-1],
            "non-manifold edges": cube + [cube[0]],
            "degenerate triangles": cube + [((0.0, 0.0, 100.0), (1.0, 0.0, 100.0), (2.0, 0.0, 100.0))],
            "mm across": box((-15, -15, 100), (15, 15, 130)),
        }
        for label, tris in cases.items():
            d = self.folder([(tris, 1, False)])
            r = self.run_checker(d)
            self.assertEqual(r.returncode, 1, label + "\n" + r.stdout)
            self.assertIn(label, r.stdout)
        d = self.folder([(cube, 0, False)])
        self.assertIn("0 magnets", self.run_checker(d).stdout)
        self.assertEqual(self.run_checker(d).returncode, 1)
        d = self.folder([(cube, 0, False)], base=(1,))  # a base piece needs no magnet
        self.assertEqual(self.run_checker(d).returncode, 0)

    def test_no_pieces_is_exit_2(self):
        d = tempfile.mkdtemp(prefix="check_stls_")
        self.assertEqual(self.run_checker(d).returncode, 2)


if __name__ == "__main__":
    unittest.main()
