#!/usr/bin/env python3
"""`make paper`: the paper (Rodriguez Echavarria, Samaroudi, Weyrich, ACM JOCCH 2020)
reproduced side by side with what sherd measures here: out/paper/index.html.

  python3 scripts/paper/make_paper.py [--out out/paper] [--sherd build/src/app/sherd]
                                      [--limit 120] [--only table2,fig6,fig8,fig10,parts]
  python3 scripts/paper/make_paper.py --page-only RESULTS.json --out DIR   (the page alone)

Every measurement goes into OUT/results.json as it is made, and the page is written again
after each section, so a long run shows what it has so far. Table 2's OpenSCAD 2021 (CGAL)
renders stop at --limit seconds (PAPER_LIMIT in the Makefile) and are marked
"> limit (paper: ...)".
"""
import argparse
import html
import json
import os
import shutil
import subprocess
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
PROFILE = os.path.join(ROOT, "examples", "saltdean-urn", "profile.json")

# Table 2 of the paper: mesh, faces, average processing time for one puzzle piece.
TABLE2 = [
    ("3D scan of amber cup", 800, "8 milliseconds", 0.008),
    ("Sphere", 42710, "18 seconds", 18),
    ("3D scan of Saltdean pot", 57050, "10 minutes", 600),
    ("3D scan of amber cup", 100000, "36 minutes", 36 * 60),
    ("3D scan of ceramic elephant", 183168, "55 minutes", 55 * 60),
    ("3D scan of Saltdean pot", 1269160, "3 hours 28 minutes", 3 * 3600 + 28 * 60),
]
FIG10 = {"m": 6, "n": 6, "R": 0.3, "A": 0.1, "rho": 0.5, "sigma": 0, "r": 4}
# Fig. 8: the same sizes of fragments, more and more ragged (A, the lateral amplitude, and
# rho, how much of it reaches the finer scales).
FIG8 = [("straight", {"m": 6, "n": 6, "R": 0.3, "A": 0.02, "rho": 0.5, "sigma": 0, "r": 4}),
        ("medium (Fig. 10's settings)", FIG10),
        ("ragged", {"m": 6, "n": 6, "R": 0.1, "A": 0.3, "rho": 0.7, "sigma": 0, "r": 4})]
FIG10_SEEDS = list(range(1, 13))
FIG10_CHOSEN = 3  # the paper applies its top row's third pattern to the 30 k model

PAPER_PARTS = [
    ("Artefact", "Saltdean urn scan, outer wall only (open), scaled to 300 mm"),
    ("Shell", "outer wall solidified to 10 mm (Blender)"),
    ("Pieces", "16 Voronoi pieces with straight edges"),
    ("Base", "7 of the 16 pieces kept as a fixed base"),
    ("Core", "one solid core, printed in 4 flat sections, through-hole for the rotating base"),
    ("Magnets", "Ø6 × 4 mm N52 discs in matching blind holes of consistent depth, pieces and core"),
    ("Assembly clues", "outlines of the pieces painted on the core"),
    ("Printing", "PLA, FDM, 0.2 mm layers, 12 % infill; the core at 0.4 mm"),
]

DEPARTURES = [
    ("The engine",
     "The paper renders every piece with OpenSCAD and CGAL (Table 2: minutes to hours a piece). "
     "sherd writes the same kind of editable .scad per piece but renders it by default with "
     "OpenSCAD 2025's Manifold kernel (WebAssembly, pinned in package-lock.json), and each "
     "piece imports only the chunk of the shell near its sector: Table 2 above shows both "
     "engines on the very same .scad."),
    ("The artefact and its shell",
     "The bundled artefact is a procedural urn (examples/saltdean-urn/profile.json), not the "
     "museum's scan, which is not public. The demo takes its outer wall alone, open at the "
     "mouth as a scan sees it (mesh.surface outer), and solidifies it to 10 mm with a level "
     "set (OpenVDB) instead of Blender's Solidify. Table 2 and the figures use the urn with "
     "both walls modelled (a closed hollow shell, kept as it is, its core in the cavity), so "
     "that the face count is the shell's, as in the paper's table."),
    ("Choosing a pattern",
     "The paper generates many patterns and picks one by eye. With \"seed\": \"auto\" sherd "
     "measures 500 candidate seeds and rotations on the shell (size across at least 50.8 mm, "
     "one part, no loose chip, room for magnets, and for ragged pieces no sliver) and keeps "
     "the best."),
    ("Algorithm 1's first split",
     "Both sides of the first closed curve can never lie in open hemispheres, so halves of the "
     "two initial sides may span more than a hemisphere; they are split first, and every later "
     "half must fit one, as the paper requires. From 8 pieces on every fragment fits one."),
    ("Algorithm 1 and slivers",
     "The paper accepts a split when both halves are simple, non-empty and within the area "
     "ratio r. With the Fig. 10 preset that gives about 19 % slivers (fragments longer than "
     "twice a round cap of their area; 61 of 320 fragments over seeds 1-20). sherd also draws "
     "a split again when a half would be such a sliver "
     "(pattern.hierarchical.max_elongation = 2; 0 restores the paper's test): 0 of 320. So "
     "sherd's Fig. 8 and Fig. 10 pieces are less sliver-like than the paper's would be with "
     "the same seeds."),
    ("Magnet holes",
     "The paper translates the cylinder ∩ piece towards O by the magnet's thickness. sherd "
     "places every hole along the normal of the face it opens in, 4.3 mm deep below that face "
     "(4 mm magnet + 0.3 mm), with the core's hole on the same line, and measures every depth "
     "on the STLs; holes are placed automatically at least 4 mm from every fracture edge "
     "instead of by hand."),
    ("Numbers and guide lines",
     "The paper paints the outlines on the core; sherd can cut them as grooves "
     "(finish.guide_lines) and engraves each piece's number on its inside."),
]


def run(cmd, log, timeout=None, cwd=None):
    """Runs cmd, its output appended to log; returns (exit code or None on time-out, seconds)."""
    t0 = time.monotonic()
    with open(log, "a") as f:
        f.write("$ " + " ".join(cmd) + "\n")
        f.flush()
        try:
            rc = subprocess.run(cmd, stdout=f, stderr=subprocess.STDOUT, timeout=timeout,
                                cwd=cwd).returncode
        except subprocess.TimeoutExpired:
            rc = None
    return rc, time.monotonic() - t0


def puzzle_config(path, name, out, triangles, pattern, extra=None):
    c = {"name": name, "input": PROFILE, "output": out,
         "mesh": {"up": "z", "height": 300, "triangles": triangles},
         "pattern": pattern, "sector": {"kerf": 0}}
    for k, v in (extra or {}).items():
        c.setdefault(k, {}).update(v)
    with open(path, "w") as f:
        json.dump(c, f, indent=1)
    return path


def read_json(path):
    with open(path) as f:
        return json.load(f)


def build_with_pictures(sherd, work, name, triangles, pattern, log):
    """sherd build, then the viewer's pictures even when verify fails (the pictures show why)."""
    out = os.path.join(work, name)
    cfg = puzzle_config(os.path.join(work, name + ".json"), name, out, triangles, pattern,
                        {"viewer": {"enabled": False}})
    rc, secs = run([sherd, "build", cfg], log)
    entry = {"name": name, "triangles": triangles, "pattern": pattern, "exit": rc,
             "seconds": round(secs, 1), "dir": out}
    man = os.path.join(out, "manifest.json")
    if os.path.exists(man):
        m = read_json(man)
        entry["ok"] = bool(m.get("ok"))
        entry["problems"] = [f"{p['name']}: {p['problems'][0]}"
                             for p in m["pieces"] + m.get("core", []) if p.get("problems")][:3]
        entry["pieces"] = len(m["pieces"])
        run([sherd, "viewer", out], log)
    entry["picture"] = os.path.join(out, "pictures", "exploded.png")
    entry["map"] = os.path.join(out, "pattern.svg")
    return entry


def table2(args, res, log):
    work = os.path.join(args.out, "work", "table2")
    os.makedirs(work, exist_ok=True)
    res["table2"] = {"limit": args.limit, "rows": []}
    for mesh, faces, paper_text, paper_s in TABLE2:
        if args.max_faces and faces > args.max_faces:
            continue
        name = f"urn-{faces}"
        out = os.path.join(work, name)
        cfg = puzzle_config(os.path.join(work, name + ".json"), name, out, faces,
                            {"kind": "voronoi", "pieces": 16, "seed": 1},
                            {"viewer": {"enabled": False}})
        rc, secs = run([args.sherd, "build", cfg], log)
        row = {"mesh": mesh, "faces": faces, "paper": paper_text, "paper_s": paper_s,
               "build_exit": rc, "build_s": round(secs, 1)}
        man = os.path.join(out, "manifest.json")
        if os.path.exists(man):
            m = read_json(man)
            times = [p["render"]["seconds"] for p in m["pieces"]
                     if isinstance(p.get("render"), dict) and "seconds" in p["render"]]
            row["urn_triangles"] = sum(p.get("triangles", 0) for p in m["pieces"])
            if times:
                row["default_mean_s"] = sum(times) / len(times)
                row["default_engine"] = m["pieces"][0]["render"].get("engine", "")
                row["default_piece01_s"] = times[0]
        shell = os.path.join(out, "mesh", "shell.stl")
        if os.path.exists(shell):
            with open(shell, "rb") as f:
                f.seek(80)
                row["shell_triangles"] = int.from_bytes(f.read(4), "little")
        # The paper's engine on the same .scad: Debian's OpenSCAD 2021.01, CGAL.
        scad = os.path.join(out, "scad", "piece_01.scad")
        if os.path.exists(scad) and args.openscad:
            tmp = os.path.join(work, name + "-cgal-piece_01.stl")
            rc2, s2 = run([args.openscad, "-o", tmp, scad], log, timeout=args.limit, cwd=out)
            row["cgal_s"] = round(s2, 2) if rc2 == 0 else None
            row["cgal_status"] = "ok" if rc2 == 0 else ("timeout" if rc2 is None else f"exit {rc2}")
        res["table2"]["rows"].append(row)
        save(args, res)


def figures(args, res, log, which):
    work = os.path.join(args.out, "work", which)
    os.makedirs(work, exist_ok=True)
    items = []
    if which == "fig6":
        for preset in ("fig6b", "fig6e"):
            p = read_json(os.path.join(ROOT, "examples", "patterns", preset + ".json"))["pattern"]
            items.append((preset, 20000, p))
    elif which == "fig8":
        for i, (label, h) in enumerate(FIG8):
            items.append((f"ragged-{i}", 20000,
                          {"kind": "hierarchical", "pieces": 16, "seed": FIG10_CHOSEN,
                           "hierarchical": h, "label": label}))
    elif which == "fig10":
        for s in FIG10_SEEDS[:args.seeds]:
            items.append((f"seed-{s}", 800,
                          {"kind": "hierarchical", "pieces": 16, "seed": s, "hierarchical": FIG10}))
        items.append((f"seed-{FIG10_CHOSEN}-30k", 30000,
                      {"kind": "hierarchical", "pieces": 16, "seed": FIG10_CHOSEN,
                       "hierarchical": FIG10}))
    res[which] = []
    for name, tri, pattern in items:
        label = pattern.pop("label", None)
        e = build_with_pictures(args.sherd, work, name, tri, pattern, log)
        if label:
            e["label"] = label
        res[which].append(e)
        save(args, res)


def demo_parts(args, res, log):
    work = os.path.join(args.out, "work", "demo")
    os.makedirs(work, exist_ok=True)
    cfg = os.path.join(ROOT, "examples", "saltdean-urn", "puzzle.json")
    out = os.path.join(work, "saltdean-urn")
    rc, secs = run([args.sherd, "build", cfg, "-o", out, "--set", "viewer.pictures=false"], log)
    parts = {"exit": rc, "seconds": round(secs, 1)}
    if os.path.exists(os.path.join(out, "manifest.json")):
        m = read_json(os.path.join(out, "manifest.json"))
        c = read_json(os.path.join(out, "puzzle.json"))
        pieces = m["pieces"]
        parts.update({
            "pieces": len(pieces),
            "pattern": f"{m['pattern']['kind']}, seed {m['pattern']['seed']}",
            "base": sum(1 for p in pieces if p.get("magnets", {}).get("base")),
            "printed": sum(1 for p in pieces if p.get("print")),
            "core": [x["name"] for x in m.get("core", [])],
            "piece_magnets": sum(p.get("magnets", {}).get("found", 0) for p in pieces),
            "core_magnets": m.get("core_magnet_holes", {}).get("count", 0),
            "engraved": sum(1 for p in pieces if p.get("magnets", {}).get("engraved")),
            "height_mm": c.get("mesh", {}).get("height"),
            "shell": c.get("shell", {}),
            "core_cfg": c.get("core", {}),
            "magnets": c.get("magnets", {}),
            "base_cfg": c.get("base", {}),
            "guide_lines": c.get("finish", {}).get("guide_lines"),
            "ok": m.get("ok"),
        })
    res["parts"] = parts
    save(args, res)


def save(args, res):
    with open(os.path.join(args.out, "results.json"), "w") as f:
        json.dump(res, f, indent=1)
    write_page(res, args.out)


# ---------------------------------------------------------------- the page

def fmt_s(s):
    if s is None:
        return "-"
    if s < 1:
        return f"{s * 1000:.0f} ms"
    if s < 120:
        return f"{s:.1f} s"
    if s < 7200:
        return f"{s / 60:.0f} min"
    return f"{s / 3600:.1f} h"


def rel(path, out):
    return html.escape(os.path.relpath(path, out))


def figure_cells(items, out, caption):
    cells = []
    for e in items:
        pic = e.get("picture")
        img = (f'<img src="{rel(pic, out)}" alt="{html.escape(e["name"])}">'
               if pic and os.path.exists(pic) else '<div class="missing">no picture</div>')
        mp = e.get("map")
        small = (f'<img class="map" src="{rel(mp, out)}" alt="pattern map">'
                 if mp and os.path.exists(mp) else "")
        verdict = ("verify PASS" if e.get("ok") else
                   "verify FAIL: " + html.escape("; ".join(e.get("problems", [])) or
                                                 f"exit {e.get('exit')}"))
        cells.append(f'<figure>{img}{small}<figcaption><b>{html.escape(caption(e))}</b><br>'
                     f'<span class="{"pass" if e.get("ok") else "fail"}">{verdict}</span>'
                     f'</figcaption></figure>')
    return "\n".join(cells)


def write_page(res, out):
    h = []
    h.append("""<!doctype html><meta charset="utf-8">
<title>sherd: the paper reproduced</title>
<style>
body{font-family:sans-serif;max-width:1250px;margin:20px auto;padding:0 12px;color:#222}
table{border-collapse:collapse;margin:8px 0} td,th{border:1px solid #bbb;padding:4px 8px;text-align:left;vertical-align:top}
th{background:#eee} td.num{text-align:right}
figure{display:inline-block;width:280px;margin:6px;vertical-align:top;border:1px solid #ddd;padding:4px}
figure img{width:100%} figure img.map{width:100%;border-top:1px solid #eee}
figcaption{font-size:12px} .pass{color:#080} .fail{color:#a00} .missing{height:180px;background:#f4f4f4}
.note{font-size:13px;color:#444}
</style>
<h1>Fracturing artefacts into 3D printable puzzles: the paper and sherd, side by side</h1>
<p class="note">Rodriguez Echavarria, Samaroudi and Weyrich, ACM JOCCH 13(1), 2020, section 4 and
Appendix A, beside what sherd measures on this machine. Written by <code>make paper</code>
(scripts/paper/make_paper.py); the figures measured are in results.json.</p>""")
    meta = res.get("meta", {})
    if meta:
        h.append(f'<p class="note">Run {html.escape(meta.get("started", ""))}, '
                 f'{html.escape(str(meta.get("cpus", "")))} CPUs, load average at the start '
                 f'{html.escape(str(meta.get("load", "")))}, tree {html.escape(meta.get("tree", ""))}; '
                 f'{html.escape(fmt_s(meta.get("seconds")) if meta.get("seconds") else "still running")}.</p>')

    t = res.get("table2")
    h.append("<h2>Table 2: time per piece</h2>")
    if t:
        lim = t["limit"]
        h.append(f"""<p class="note">The paper: OpenSCAD with CGAL on an Intel Core i9 laptop, each piece
the whole scan intersected with its sector. Here: the procedural urn (<code>sherd urn</code>'s
generator, examples/saltdean-urn/profile.json) at the paper's face count, 16 Voronoi pieces (seed 1);
sherd builds it with the default engine, then Debian's OpenSCAD 2021.01 (CGAL, the paper's engine)
renders the same <code>scad/piece_01.scad</code>, stopped after {lim:g} s. sherd's .scad
imports only the chunk of the shell near the piece's sector, and cuts more than the paper's
bare intersection: magnet holes along the face normal and the engraved number (so CGAL takes
seconds even at 800 faces, where the paper's piece took 8 ms).</p>
<table><tr><th>paper's mesh</th><th>faces</th><th>paper (CGAL, per piece)</th>
<th>urn here: shell triangles</th><th>OpenSCAD 2021 CGAL, piece_01</th>
<th>default engine, piece_01</th><th>default engine, mean of 16 pieces</th><th>whole sherd build</th></tr>""")
        for r in t["rows"]:
            if r.get("cgal_status") == "ok":
                cgal = fmt_s(r.get("cgal_s"))
            elif r.get("cgal_status") == "timeout":
                cgal = f"&gt; {lim:g} s (paper: {html.escape(r['paper'])})"
            else:
                cgal = html.escape(r.get("cgal_status", "not run"))
            engine = html.escape(r.get("default_engine", ""))
            h.append(f"<tr><td>{html.escape(r['mesh'])}</td><td class=num>{r['faces']:,}</td>"
                     f"<td>{html.escape(r['paper'])}</td>"
                     f"<td class=num>{r.get('shell_triangles', 0):,}</td><td>{cgal}</td>"
                     f"<td>{fmt_s(r.get('default_piece01_s'))}</td>"
                     f"<td title=\"{engine}\">{fmt_s(r.get('default_mean_s'))}</td>"
                     f"<td>{fmt_s(r.get('build_s'))}"
                     f"{'' if r.get('build_exit') == 0 else ' (exit ' + str(r.get('build_exit')) + ')'}"
                     f"</td></tr>")
        h.append("</table>")
        if t["rows"]:
            h.append(f'<p class="note">Default engine: {html.escape(t["rows"][0].get("default_engine", ""))}. '
                     "Times are wall times on a machine shared with other work: compare the "
                     "ratios within a row.</p>")
    else:
        h.append("<p>not measured in this run</p>")

    def section(key, title, note, caption):
        items = res.get(key)
        h.append(f"<h2>{title}</h2><p class=note>{note}</p>")
        h.append(figure_cells(items, out, caption) if items else "<p>not measured in this run</p>")

    params = lambda e: ", ".join(f"{k} {v}" for k, v in e["pattern"].get("hierarchical", {}).items())
    section("fig6", "Fig. 6: the parameters of Table 1",
            "The paper's Fig. 6b (low A, medium ρ: straight edges) and 6e (higher A, lower R: "
            "ragged), as patterns (examples/patterns/) and as the pieces sherd cuts from the urn "
            "(20 k triangles, 16 pieces, seed 1), exploded; the pattern map below each picture.",
            lambda e: f"{e['name']}: {params(e)}")
    section("fig8", "Fig. 8: levels of raggedness on the urn",
            "Similar-sized fragments (16 pieces, r = 4, the same seed), more and more ragged.",
            lambda e: f"{e.get('label', e['name'])}: {params(e)}")
    f10 = res.get("fig10") or []
    section("fig10", "Fig. 10: twelve seeds on the 800-face preview, and one on 30 k",
            "m 6, n 6, R 0.3, A 0.1, ρ 0.5, σ 0: twelve consecutive seeds on the urn simplified "
            "to 800 triangles, as the paper previews; the last picture is seed "
            f"{FIG10_CHOSEN}'s pattern applied to the urn at 30 000 triangles (the paper's "
            "bottom row). Seeds are not chosen: as in the paper, some configurations work "
            "better than others, and verify says which fail and why.",
            lambda e: f"seed {e['pattern']['seed']}, {e['triangles']:,} triangles")
    del f10

    p = res.get("parts")
    h.append("<h2>The Saltdean puzzle's parts: the paper and sherd's demo</h2>")
    if p and "pieces" in p:
        core = p.get("core", [])
        sections = [c for c in core if c.startswith("core_section")]
        shell = p.get("shell") or {}
        mags = p.get("magnets") or {}
        sherd_parts = {
            "Artefact": f"procedural urn, {p.get('height_mm')} mm tall (examples/saltdean-urn)",
            "Shell": f"{shell.get('thickness', 10)} mm, mode {shell.get('mode', 'auto')}",
            "Pieces": f"{p['pieces']} pieces, {p.get('pattern')}",
            "Base": f"{p.get('base')} base pieces (base.pieces)",
            "Core": f"{'a core' if 'core' in core else 'no core'} in {len(sections)} sections, "
                    f"spindle hole {(p.get('core_cfg') or {}).get('spindle_diameter', 20)} mm",
            "Magnets": f"{p.get('piece_magnets')} in pieces, {p.get('core_magnets')} in the core "
                       f"(Ø{mags.get('diameter', 6)} × {mags.get('height', 4)} mm)",
            "Assembly clues": f"numbers engraved on {p.get('engraved')} pieces; guide lines "
                              f"{'on' if p.get('guide_lines') else 'off'}",
            "Printing": "sherd print: PrusaSlicer, PLA, 0.2 mm layers, 12 % infill, core 0.4 mm",
        }
        h.append("<table><tr><th></th><th>paper (section 4)</th><th>sherd's demo (make demo)</th></tr>")
        for k, v in PAPER_PARTS:
            h.append(f"<tr><th>{k}</th><td>{html.escape(v)}</td><td>{html.escape(sherd_parts.get(k, ''))}</td></tr>")
        h.append("</table>")
        h.append(f'<p class="note">The demo built in {fmt_s(p.get("seconds"))}, verify '
                 f'{"PASS" if p.get("ok") else "FAIL"}.</p>')
    else:
        h.append("<p>not measured in this run</p>")

    h.append("<h2>Where sherd departs from the paper and why</h2><table>")
    for k, v in DEPARTURES:
        h.append(f"<tr><th>{html.escape(k)}</th><td>{html.escape(v)}</td></tr>")
    h.append("</table>")
    with open(os.path.join(out, "index.html.tmp"), "w") as f:
        f.write("\n".join(h) + "\n")
    os.replace(os.path.join(out, "index.html.tmp"), os.path.join(out, "index.html"))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--out", default=os.path.join(ROOT, "out", "paper"))
    ap.add_argument("--sherd", default=os.path.join(ROOT, "build", "src", "app", "sherd"))
    ap.add_argument("--openscad", default=shutil.which("openscad") or "")
    ap.add_argument("--limit", type=float, default=120, help="seconds for one CGAL render")
    ap.add_argument("--max-faces", type=int, default=0, help="skip Table 2 rows above this")
    ap.add_argument("--seeds", type=int, default=len(FIG10_SEEDS), help="Fig. 10 seeds")
    ap.add_argument("--only", default="table2,fig6,fig8,fig10,parts")
    ap.add_argument("--page-only", metavar="RESULTS", help="write the page from results.json")
    args = ap.parse_args()
    args.out = os.path.abspath(args.out)
    os.makedirs(args.out, exist_ok=True)
    if args.page_only:
        write_page(read_json(args.page_only), args.out)
        print(f"paper: {os.path.join(args.out, 'index.html')}")
        return 0
    if not os.access(args.sherd, os.X_OK):
        print(f"paper: {args.sherd} is not built: run `make build` first", file=sys.stderr)
        return 2
    log = os.path.join(args.out, "paper.log")
    open(log, "w").close()
    t0 = time.monotonic()
    tree = subprocess.run(["git", "-C", ROOT, "rev-parse", "--short", "HEAD"],
                          capture_output=True, text=True).stdout.strip()
    res = {"meta": {"started": time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime()),
                    "cpus": os.cpu_count(), "load": round(os.getloadavg()[0], 1), "tree": tree}}
    steps = {"table2": lambda: table2(args, res, log),
             "fig6": lambda: figures(args, res, log, "fig6"),
             "fig8": lambda: figures(args, res, log, "fig8"),
             "fig10": lambda: figures(args, res, log, "fig10"),
             "parts": lambda: demo_parts(args, res, log)}
    for name in args.only.split(","):
        print(f"paper: {name} ...", flush=True)
        steps[name]()
    res["meta"]["seconds"] = round(time.monotonic() - t0, 1)
    save(args, res)
    print(f"paper: {os.path.join(args.out, 'index.html')} in {res['meta']['seconds']:.0f} s "
          f"(log: {log})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
