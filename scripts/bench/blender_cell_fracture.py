# Blender's Cell Fracture add-on on sherd's shell, with sherd's own cells.
#
#   blender -b -t 2 --factory-startup --python scripts/bench/blender_cell_fracture.py -- \
#       --shell out/X/mesh/shell.stl --pattern out/X/pattern.json --solver FAST|EXACT [--out DIR]
#
# The add-on builds 3D Voronoi cells of points. sherd's pieces are spherical
# Voronoi sectors from the centre O (the origin of out/X/mesh/shell.stl), so the
# points are O + R * site for every site of pattern.json: points on one sphere
# around O have bisector planes through O, and the add-on's cells (each bounded
# by the mesh's bounding box) are exactly sherd's sectors there. Cells and
# booleans are the add-on's own functions (object_fracture_cell), with one
# change: the boolean modifier's solver is set (FAST or EXACT).
#
# Prints one JSON line: {"solver", "pieces", "empty", "watertight", "seconds",
# "cells_seconds", "boolean_seconds", "volume_sum", "shell_volume", "per_piece"}.
import argparse
import json
import sys
import time
import types

import bmesh
import bpy
from mathutils import Vector


def parse():
    argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    ap = argparse.ArgumentParser()
    ap.add_argument("--shell", required=True)
    ap.add_argument("--pattern", required=True)
    ap.add_argument("--solver", default="FAST", choices=["FAST", "EXACT"])
    ap.add_argument("--radius", type=float, default=100.0, help="sphere of the points, mm")
    ap.add_argument("--out", default="", help="write piece_NN.stl here")
    return ap.parse_args(argv)


def load_setup_module(solver):
    """The add-on's fracture_cell_setup with the boolean's solver set."""
    import addon_utils
    addon_utils.enable("object_fracture_cell", default_set=True)
    import object_fracture_cell.fracture_cell_setup as setup
    src = open(setup.__file__).read()
    needle = "mod.operation = 'INTERSECT'"
    if needle not in src:
        raise SystemExit("object_fracture_cell changed: no boolean modifier line to set the solver on")
    src = src.replace(needle, needle + "\n        mod.solver = %r" % solver)
    mod = types.ModuleType("object_fracture_cell.fracture_cell_setup_bench")
    mod.__package__ = "object_fracture_cell"
    mod.__file__ = setup.__file__
    exec(compile(src, setup.__file__, "exec"), mod.__dict__)
    return mod


def watertight(obj):
    bm = bmesh.new()
    bm.from_mesh(obj.data)
    ok = len(bm.faces) > 0 and all(e.is_manifold and not e.is_boundary for e in bm.edges)
    vol = bm.calc_volume(signed=True)
    bm.free()
    return ok, vol


def main():
    a = parse()
    setup = load_setup_module(a.solver)
    bpy.ops.wm.read_factory_settings(use_empty=True)
    import addon_utils
    addon_utils.enable("io_mesh_stl", default_set=True)
    t0 = time.time()
    bpy.ops.import_mesh.stl(filepath=a.shell)
    shell = bpy.context.selected_objects[0]
    t_import = time.time() - t0
    sites = [f["site"] for f in json.load(open(a.pattern))["fragments"]]
    # The points: a child object whose vertices the add-on reads ('VERT_CHILD').
    pts = bpy.data.meshes.new("sites")
    pts.from_pydata([Vector(s) * a.radius for s in sites], [], [])
    pts_obj = bpy.data.objects.new("sites", pts)
    bpy.context.collection.objects.link(pts_obj)
    pts_obj.parent = shell
    _, shell_volume = watertight(shell)

    ctx = bpy.context
    t1 = time.time()
    cells = setup.cell_fracture_objects(ctx, ctx.collection, shell, source={"VERT_CHILD"}, clean=True)
    t2 = time.time()
    pieces = setup.cell_fracture_boolean(ctx, ctx.collection, shell, cells, clean=True, remove_doubles=True)
    t3 = time.time()
    per = []
    for obj in pieces:
        ok, vol = watertight(obj)
        per.append({"name": obj.name, "watertight": ok, "volume": vol, "triangles": sum(len(p.vertices) - 2 for p in obj.data.polygons)})
        if a.out:
            import os
            os.makedirs(a.out, exist_ok=True)
            bpy.ops.object.select_all(action="DESELECT")
            obj.select_set(True)
            bpy.ops.export_mesh.stl(filepath=os.path.join(a.out, obj.name + ".stl"), use_selection=True)
    t4 = time.time()
    report = {
        "solver": a.solver,
        "cells": len(cells),
        "pieces": len(pieces),
        "empty": len(sites) - len(pieces),
        "watertight": sum(p["watertight"] for p in per),
        "seconds": t3 - t1,
        "import_seconds": t_import,
        "cells_seconds": t2 - t1,
        "boolean_seconds": t3 - t2,
        "check_export_seconds": t4 - t3,
        "volume_sum": sum(p["volume"] for p in per),
        "shell_volume": shell_volume,
        "per_piece": per,
    }
    print("SHERD_BENCH " + json.dumps(report), flush=True)


main()
