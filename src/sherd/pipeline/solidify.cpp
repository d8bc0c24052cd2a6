#include "sherd/pipeline/solidify.h"

#include <fmt/format.h>

#include <fstream>
#include <map>
#include <mutex>
#include <numbers>
#include <set>
#include <thread>

#include "sherd/base/cancel.h"
#include "sherd/base/errors.h"
#include "sherd/mesh/measure.h"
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
#include "sherd/shell/offset.h"
#include "sherd/shell/repair.h"
#include "sherd/shell/shell.h"

namespace sherd {

EngineRequest engine_request(const Config& c) {
  EngineRequest req;
  req.engine = c.at("render.engine").get<std::string>();
  req.openscad_path = c.at("render.openscad").get<std::string>();
  return req;
}

Engine configured_engine(const Config& c, const std::function<void(const std::string&)>& say) {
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
  static std::set<std::pair<std::string, std::string>> told;
  if (say && told.insert(key).second) say("engine: " + it->second.summary());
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
  json cuts = json::array();
  for (const TierCut& cut : l.cuts) {
    json per_wedge = json::array();
    for (const auto& w : cut.sites) {
      json pins = json::array();
      for (const auto& xy : w) pins.push_back({xy[0], xy[1]});
      per_wedge.push_back(pins);
    }
    cuts.push_back({{"z", cut.z}, {"sites", per_wedge}});
  }
  json j = {{"size", l.size},   {"sites", sites},   {"tiers", l.tiers},
            {"z_min", l.z_min}, {"z_max", l.z_max}, {"tier_cuts", cuts}};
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
  l.tiers = j.value("tiers", 1);
  l.z_min = j.value("z_min", 0.0);
  l.z_max = j.value("z_max", 0.0);
  for (const auto& cj : j.value("tier_cuts", json::array())) {
    TierCut cut;
    cut.z = cj.at("z").get<double>();
    for (const auto& w : cj.at("sites")) {
      std::vector<std::array<double, 2>> pins;
      for (const auto& xy : w) pins.push_back({xy.at(0).get<double>(), xy.at(1).get<double>()});
      cut.sites.push_back(pins);
    }
    l.cuts.push_back(cut);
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

// core_section_1 ... core_section_{K T}: wedge k of tier t is number t K + k + 1.
std::vector<std::string> section_names(const CoreOptions& core, int tiers) {
  std::vector<std::string> names;
  for (int n = 0; core.sections > 1 && n < core.sections * std::max(1, tiers); ++n)
    names.push_back(fmt::format("core_section_{}", n + 1));
  return names;
}

}  // namespace

std::optional<CutPlane> core_mouth_cut(const Layout& out) {
  if (!std::filesystem::exists(layout_file(out))) return std::nullopt;
  const CoreLayout l = read_core_layout(out);
  if (!l.mouth) return std::nullopt;
  return CutPlane{l.mouth->centre, l.mouth->normal};
}

std::vector<std::string> write_core_scad(const Config& c, const Layout& out, const Plan& plan,
                                         std::vector<std::string>* notes) {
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
  const bool guide_lines = c.at("finish.guide_lines").get<bool>();
  const bool tiered = core.sections > 1 && layout.tiers > 1;
  TriMesh core_surface;
  if (guide_lines || tiered) core_surface = read_mesh(out.mesh_dir() / "core_surface.stl");
  if (guide_lines) cuts.grooves = guide_line_grooves(outlines, build_bvh(core_surface), {});
  if (tiered) {
    // The tier cuts keep clear of the core's magnet holes, now that they are planned.
    std::vector<Keepout> holes;
    for (const HoleCylinder& h : cuts.magnet_holes)
      holes.push_back({h.origin + h.axis * h.r0, h.origin + h.axis * h.r1,
                       h.radius / std::cos(std::numbers::pi / std::max(3, mopt.sides))});
    std::vector<std::string> cut_notes;
    layout.cuts = core_tier_cuts(core_surface, layout, core, holes, cut_notes);
    if (notes) notes->insert(notes->end(), cut_notes.begin(), cut_notes.end());
    write_core_layout(out, layout);
  }
  ShellScadPaths paths;
  std::vector<std::string> stems{"core"};
  write_text_atomic(out.scad("core"), core_scad(paths, layout, cuts, core));
  for (const std::string& name : section_names(core, layout.tiers)) stems.push_back(name);
  for (int t = 0; core.sections > 1 && t < layout.tiers; ++t)
    for (int k = 0; k < core.sections; ++k)
      write_text_atomic(out.scad(stems[static_cast<std::size_t>(1 + t * core.sections + k)]),
                        core_section_scad(k, paths, layout, cuts, core, t));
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
  if (core.sections > 1 && layout.tiers > 1)
    notes.push_back(fmt::format(
        "the core is {:.0f} mm tall, more than fits print.bed [{}, {}, {}] lying flat: each of "
        "its {} sections is cut across in {} tiers ({} printed sections; core.tiers)",
        layout.z_max - layout.z_min, core.bed[0], core.bed[1], core.bed[2], core.sections,
        layout.tiers, core.sections * layout.tiers));
  write_core_layout(out, layout);
  std::vector<std::string> targets{"core"};
  for (const std::string& name : section_names(core, layout.tiers)) targets.push_back(name);
  std::filesystem::create_directories(out.scad_dir());
  write_text_atomic(out.scad("shell_lib"), shell_library_scad());
  write_text_atomic(out.scad("puzzle"), puzzle_library_scad());  // shell_lib uses its sherd_hole
  return targets;
}

namespace {

RepairOptions repair_options(const Config& c) {
  RepairOptions repair;
  repair.keep_all_components = c.at("repair.keep_all_components").get<bool>();
  repair.max_hole_size = c.at("repair.max_hole_size").get<double>();
  repair.min_largest_share = c.at("repair.min_largest_share").get<double>();
  return repair;
}

}  // namespace

std::optional<TriMesh> part_solidified(const Config& c, const TriMesh& scan) {
  RepairOptions repair = repair_options(c);
  repair.intersection_samples = 1;  // only which part is kept matters here
  ScanReport report;
  try {
    TriMesh kept = repair_scan(scan, repair, &report);
    if (report.components_kept < report.components_found) return kept;
  } catch (const GeometryError&) {
    // Nothing usable: solidify says so.
  }
  return std::nullopt;
}

Solidified solidify(const Config& c, const TriMesh& scan, const Layout& out,
                    const RunFlags& flags) {
  auto say = [&](const std::string& line) { stage::say(flags, line); };
  Solidified result;

  const RepairOptions repair = repair_options(c);
  ScanReport scan_report;
  TriMesh repaired = repair_scan(scan, repair, &scan_report);
  cancel::throw_if_cancelled("prepare");
  result.notes = scan_report.notes;
  for (const auto& n : scan_report.notes) say("prepare: repair: " + n);

  ShellOptions opt;
  opt.thickness = c.at("shell.thickness").get<double>();
  opt.clearance = c.at("shell.clearance").get<double>();
  if (c.at("shell.voxel").is_number()) opt.voxel = c.at("shell.voxel").get<double>();
  opt.simplify_error = c.at("shell.simplify_error").get<double>();
  opt.by_winding_number = scan_report.join_parts;
  say(fmt::format("prepare: solidifying: shell {} mm, core clearance {} mm", opt.thickness,
                  opt.clearance));
  const bool star_shaped = c.at("core.star_shaped").get<bool>();
  // The scan as it came is a second witness of its inside where the repair may have broken it;
  // parts kept to be joined are the scan's own, oriented: no second level set for them.
  const TriMesh* as_scanned = scan_report.join_parts ? nullptr : &scan;
  std::vector<std::string> cut_notes;
  ShellSurfaces s = star_shaped
                        ? star_shell_surfaces(repaired, opt, c.at("core.max_slope").get<double>(),
                                              cut_notes, as_scanned)
                        : make_shell_surfaces(repaired, opt, as_scanned);
  cancel::throw_if_cancelled("prepare");
  if (s.by_winding_number)
    cut_notes.insert(
        cut_notes.begin(),
        scan_report.join_parts
            ? "its inside told by the winding number of all its parts (their union): the outer "
              "surface is remeshed at the voxel size"
            : "its inside told by its winding number (a flood fill leaked through the scan): the "
              "outer surface is remeshed at the voxel size");
  for (const std::string& note : cut_notes) {
    result.notes.push_back(note);
    say("prepare: note: " + note);
  }
  cancel::throw_if_cancelled("prepare");
  result.voxel = s.voxel;
  write_stl(s.outer, out.mesh_dir() / "outer.stl");
  write_stl(s.inner, out.mesh_dir() / "inner.stl");
  say(fmt::format(
      "prepare: offset surfaces at {:.2f} mm voxels: inner {} triangles, core {} triangles{}{}",
      s.voxel, s.inner.triangles.size(), s.core.triangles.size(),
      opt.simplify_error > 0 ? fmt::format(" (simplified within {} mm)", opt.simplify_error) : "",
      s.mouth ? ", mouth left open" : ""));

  const std::size_t first_core_note = result.notes.size();
  result.core_targets = write_core_inputs(c, s, out, result.notes);
  for (std::size_t k = first_core_note; k < result.notes.size(); ++k)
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
  Engine engine = configured_engine(c, say);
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
