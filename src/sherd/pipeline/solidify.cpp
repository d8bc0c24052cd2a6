#include "sherd/pipeline/solidify.h"

#include <fmt/format.h>

#include <fstream>
#include <map>
#include <mutex>

#include "sherd/base/errors.h"
#include "sherd/mesh/raycast.h"
#include "sherd/mesh/read_mesh.h"
#include "sherd/mesh/topology.h"
#include "sherd/pipeline/options.h"
#include "sherd/pipeline/stage_util.h"
#include "sherd/puzzle/engrave.h"
#include "sherd/puzzle/magnet_plan.h"
#include "sherd/puzzle/plan.h"
#include "sherd/render/driver.h"
#include "sherd/render/engine.h"
#include "sherd/scad/emit.h"
#include "sherd/scad/shell_scad.h"
#include "sherd/shell/repair.h"
#include "sherd/shell/shell.h"

namespace sherd {

EngineRequest engine_request(const Config& c) {
  EngineRequest req;
  req.engine = c.at("render.engine").get<std::string>();
  req.openscad_path = c.at("render.openscad").get<std::string>();
  return req;
}

Engine configured_engine(const Config& c) {
  EngineRequest req = engine_request(c);
  // Finding an engine starts programs (openscad --help, node): once per run is enough.
  // Thread-safe: `sherd build` looks for it on a thread of its own while the
  // first stages run; a second caller waits for the first.
  static std::mutex mutex;
  std::lock_guard lock(mutex);
  static std::map<std::pair<std::string, std::string>, Engine> found;
  auto key = std::make_pair(req.engine, req.openscad_path);
  auto it = found.find(key);
  if (it == found.end()) it = found.emplace(key, find_engine(req)).first;
  return it->second;
}

namespace {

using nlohmann::json;

std::filesystem::path layout_file(const Layout& out) { return out.mesh_dir() / "core_layout.json"; }

// The core's layout outlives prepare: the scad stage adds the magnet holes.
void write_core_layout(const Layout& out, const CoreLayout& l) {
  json sites = json::array();
  for (const auto& face : l.sites) {
    json f = json::array();
    for (const auto& s : face) f.push_back({s.radius, s.z});
    sites.push_back(f);
  }
  json j = {{"size", l.size}, {"sites", sites}};
  if (l.mouth) {
    json pts = json::array();
    for (const auto& p : l.mouth->points) pts.push_back(vec_json(p));
    j["mouth"] = {{"points", pts},
                  {"centre", vec_json(l.mouth->centre)},
                  {"normal", vec_json(l.mouth->normal)},
                  {"radius", l.mouth->radius}};
  }
  write_text_atomic(layout_file(out), j.dump() + "\n");
}

CoreLayout read_core_layout(const Layout& out) {
  std::ifstream in(layout_file(out));
  if (!in)
    throw InputError(
        fmt::format("{} is missing: run `sherd prepare` first", layout_file(out).string()));
  json j = json::parse(in);
  CoreLayout l;
  l.size = j.at("size").get<double>();
  for (const auto& f : j.at("sites")) {
    std::vector<PinSite> face;
    for (const auto& s : f) face.push_back({s.at(0).get<double>(), s.at(1).get<double>()});
    l.sites.push_back(face);
  }
  if (j.contains("mouth")) {
    MouthLoop m;
    for (const auto& p : j["mouth"].at("points")) m.points.push_back(json_vec(p));
    m.centre = json_vec(j["mouth"].at("centre"));
    m.normal = json_vec(j["mouth"].at("normal"));
    m.radius = j["mouth"].at("radius").get<double>();
    l.mouth = m;
  }
  return l;
}

}  // namespace

std::vector<std::string> write_core_scad(const Config& c, const Layout& out, const Plan& plan) {
  CoreOptions core = core_options(c);
  CoreLayout layout = read_core_layout(out);
  MagnetOptions mopt = magnet_options(c);
  MagnetPlan mp;
  std::vector<std::vector<Vec3>> outlines;
  for (const auto& p : plan.pieces) {
    mp.pieces.push_back(p.magnets);
    if (p.base) mp.base.push_back(p.index);
    outlines.push_back(p.outline);
  }
  CoreCuts cuts;
  cuts.magnet_holes = core_holes(mp, mopt);
  cuts.hole_sides = mopt.sides;
  if (c.at("base.fuse").get<bool>())
    for (const auto& p : plan.pieces)
      if (p.base && p.holds_material) cuts.fused.push_back(sector_mesh(p.sector));
  if (c.at("finish.guide_lines").get<bool>()) {
    Bvh core_bvh = build_bvh(read_mesh(out.mesh_dir() / "core_surface.stl"));
    cuts.grooves = guide_line_grooves(outlines, core_bvh, {});
  }
  ShellScadPaths paths;
  std::vector<std::string> stems{"core"};
  write_text_atomic(out.scad("core"), core_scad(paths, layout, cuts, core));
  if (core.sections > 1)
    for (int k = 0; k < core.sections; ++k) {
      stems.push_back(fmt::format("core_section_{}", k + 1));
      write_text_atomic(out.scad(stems.back()), core_section_scad(k, paths, layout, cuts, core));
    }
  return stems;
}

std::vector<std::string> write_core_inputs(const Config& c, const ShellSurfaces& s,
                                           const Layout& out, std::vector<std::string>& notes) {
  write_stl(s.core, out.mesh_dir() / "core_surface.stl");
  // The core's .scad waits for the plan (its magnet holes); its layout is kept.
  CoreOptions core = core_options(c);
  CoreLayout layout = core_layout(s, core);
  for (std::size_t j = 0; core.sections > 1 && j < layout.sites.size(); ++j)
    if (layout.sites[j].empty())
      notes.push_back(
          fmt::format("no room for alignment pins on core cut face {} (core.pin_length {} mm, "
                      "core.pin_diameter {} mm): those sections align on the spindle only",
                      j, core.pin_length, core.pin_diameter));
  write_core_layout(out, layout);
  std::vector<std::string> targets{"core"};
  for (int k = 0; core.sections > 1 && k < core.sections; ++k)
    targets.push_back(fmt::format("core_section_{}", k + 1));
  std::filesystem::create_directories(out.scad_dir());
  write_text_atomic(out.scad("shell_lib"), shell_library_scad());
  write_text_atomic(out.scad("puzzle"), puzzle_library_scad());  // shell_lib uses its sherd_hole
  return targets;
}

Solidified solidify(const Config& c, const TriMesh& scan, const Layout& out,
                    const RunFlags& flags) {
  auto say = [&](const std::string& line) { stage::say(flags, line); };
  Solidified result;

  RepairOptions repair;
  repair.keep_all_components = c.at("repair.keep_all_components").get<bool>();
  repair.max_hole_size = c.at("repair.max_hole_size").get<double>();
  ScanReport scan_report;
  TriMesh repaired = repair_scan(scan, repair, &scan_report);
  result.notes = scan_report.notes;
  for (const auto& n : scan_report.notes) say("prepare: repair: " + n);

  ShellOptions opt;
  opt.thickness = c.at("shell.thickness").get<double>();
  opt.clearance = c.at("shell.clearance").get<double>();
  if (c.at("shell.voxel").is_number()) opt.voxel = c.at("shell.voxel").get<double>();
  opt.simplify_error = c.at("shell.simplify_error").get<double>();
  say(fmt::format("prepare: solidifying: shell {} mm, core clearance {} mm", opt.thickness,
                  opt.clearance));
  ShellSurfaces s = make_shell_surfaces(repaired, opt);
  result.voxel = s.voxel;
  if (s.by_winding_number) {
    result.notes.push_back(
        "its inside told by its winding number (a flood fill leaked through the scan): the outer "
        "surface is remeshed at the voxel size");
    say("prepare: note: " + result.notes.back());
  }
  write_stl(s.outer, out.mesh_dir() / "outer.stl");
  write_stl(s.inner, out.mesh_dir() / "inner.stl");
  say(fmt::format(
      "prepare: offset surfaces at {:.2f} mm voxels: inner {} triangles, core {} triangles{}{}",
      s.voxel, s.inner.triangles.size(), s.core.triangles.size(),
      opt.simplify_error > 0 ? fmt::format(" (simplified within {} mm)", opt.simplify_error) : "",
      s.mouth ? ", mouth left open" : ""));

  result.core_targets = write_core_inputs(c, s, out, result.notes);
  for (std::size_t k = scan_report.notes.size(); k < result.notes.size(); ++k)
    say("prepare: note: " + result.notes[k]);
  ShellScadPaths paths;
  write_text_atomic(out.scad("shell"), shell_scad(paths));

  // The shell is a boolean of OpenSCAD's, like the pieces; they all import it.
  RenderJob job;
  job.name = "shell";
  job.scad = out.scad("shell");
  job.output = out.shell();
  job.inputs = {out.mesh_dir() / "outer.stl", out.mesh_dir() / "inner.stl", out.scad("shell_lib"),
                out.scad("puzzle")};
  RenderOptions ro;
  ro.jobs = 1;
  ro.timeout_s = c.at("render.timeout").get<double>();
  ro.log_dir = out.logs_dir();
  ro.force = flags.force;
  ro.on_line = flags.report;
  ro.pool = flags.workers;
  Engine engine = configured_engine(c);
  auto results = render_jobs(engine, {job}, ro);
  stage::throw_if_interrupted(results, "prepare");
  if (!all_ok(results))
    throw GeometryError(fmt::format("prepare: rendering the shell failed: {}", summary(results)));
  TriMesh shell = read_mesh(out.shell());
  TopologyReport t = analyze(shell);
  require_closed(t, out.shell().string());
  result.shell_volume = t.volume;
  say(fmt::format("prepare: shell {} ({})", out.shell().string(), t.summary()));
  return result;
}

}  // namespace sherd
