// `sherd verify`: checks every STL and writes manifest.json.
#include <cmath>
#include <optional>

#include "sherd/fracture/pattern_io.h"
#include "sherd/mesh/measure.h"
#include "sherd/mesh/raycast.h"
#include "sherd/mesh/read_mesh.h"
#include "sherd/mesh/topology.h"
#include "sherd/base/parallel.h"
#include "sherd/pipeline/stage_util.h"
#include "sherd/report/assembly_svg.h"
#include "sherd/verify/magnet_check.h"
#include "sherd/puzzle/magnet_plan.h"
#include "sherd/search/metrics.h"
#include "sherd/verify/verify.h"

namespace sherd {
namespace {

using namespace stage;

// The sheet staff assemble from: map, base pieces, magnets per piece, polarity.
void write_assembly_sheet(const Config& c, const Layout& out, const Plan& plan) {
  AssemblySheet sheet;
  sheet.title = c.name();
  sheet.base_fused = c.at("base.fuse").get<bool>();
  for (const auto& p : plan.pieces) {
    AssemblyPiece a;
    a.base = p.base;
    a.printed = p.holds_material;
    for (const auto& m : p.magnets.magnets) a.magnets.push_back(m.direction);
    if (!p.magnets.problems.empty()) a.note = p.magnets.problems.front();
    sheet.pieces.push_back(a);
  }
  write_text_atomic(out.root / "assembly.html", assembly_html(read_pattern_json(out.pattern_json()), sheet));
}

}  // namespace

bool run_verify(const Config& c, const RunFlags& flags) {
  Layout out(c.output());
  Plan plan = read_plan(out);
  TriMesh shell = read_mesh(out.shell());
  // Magnet holes first: what they measure removed goes back into the volume sum.
  Bvh shell_bvh = build_bvh(shell);
  MagnetOptions mopt = magnet_options(c);
  MagnetPlan mp;
  for (const auto& p : plan.pieces) {
    mp.pieces.push_back(p.magnets);
    if (p.base) mp.base.push_back(p.index);
  }
  std::vector<HoleCylinder> all_core_holes = core_holes(mp, mopt);
  const double shell_clearance = clearance_at_origin(shell_bvh);
  const PointSet shell_vertices(shell.vertices);
  VerifyOptions opt;
  opt.sector_tolerance = c.at("verify.sector_tolerance").get<double>() + plan.kerf;
  opt.volume_tolerance = c.at("verify.volume_tolerance").get<double>();
  opt.check_volume_sum = plan.kerf == 0;
  Pattern pattern = read_pattern_json(out.pattern_json());

  // Each piece's STL is read once and checked on its own thread: its shape,
  // its magnet holes (what they removed goes back into the volume sum) and
  // the size measures.
  const std::size_t n = plan.pieces.size();
  std::vector<PieceSpec> specs(n);
  std::vector<PieceCheck> checks(n);
  std::vector<json> magnet_reports(n);
  std::vector<std::optional<PieceMetrics>> metrics(n);
  parallel_for(n, 0, [&](std::size_t i) {
    const PlannedPiece& p = plan.pieces[i];
    PieceSpec spec{p.name, out.stl(p.name), p.outline, p.holds_material};
    json mj = {{"planned", p.magnets.planned}, {"placed", p.magnets.magnets.size()}, {"base", p.base},
               {"engraved", !p.engraving.empty()}, {"problems", json::array()}};
    for (const auto& problem : p.magnets.problems) mj["problems"].push_back("plan: " + problem);
    std::optional<TriMesh> mesh;
    try {
      if (fs::exists(spec.stl)) mesh = read_mesh(spec.stl);
    } catch (const InputError&) {
    }
    if (!mesh) {
      checks[i] = check_piece(spec, opt);  // says what is wrong with the file
    } else {
      if (p.holds_material && !mopt.paper_construction) {
        MagnetCheckOptions mco;
        mco.shell_clearance_at_origin = shell_clearance;
        mco.shell_vertices = &shell_vertices;
        if (!p.engraving.empty()) mco.allowed.push_back({p.engraving_centre, p.engraving_radius + 0.01});
        MagnetCheck mc = check_magnets(p.name, *mesh, shell_bvh, p.outline, plan.kerf, piece_holes(p.magnets, mopt),
                                       all_core_holes, mopt, mco);
        mj["found"] = mc.found;
        json holes = json::array();
        for (const auto& h : mc.holes) {
          spec.removed_volume += h.removed_volume;
          holes.push_back({{"designed_mm3", h.designed_volume}, {"removed_mm3", h.removed_volume},
                           {"edge_distance_mm", h.edge_distance}, {"skin_mm", h.skin}, {"core_offset_mm", h.core_offset}});
        }
        mj["holes"] = holes;
        for (const auto& problem : mc.problems) mj["problems"].push_back(problem);
        mj["ok"] = mc.ok();
      }
      checks[i] = check_piece_mesh(spec, *mesh, opt);
      metrics[i] = measure_piece_stl(*mesh, pattern.fragments.at(p.index));
    }
    magnet_reports[i] = std::move(mj);
    specs[i] = std::move(spec);
  });
  VerifyReport report = sum_up(specs, std::move(checks), signed_volume(shell), opt);

  json manifest = report_to_json(report);
  const bool has_core = !core_targets(out).empty();
  json render_log = fs::exists(out.render_log()) ? read_json(out.render_log(), "render") : json::object();
  // Size across and outer area measured on the STLs (the paper's 50.8 mm rule),
  // beside the search's estimate when the seed was chosen by `search`.
  json chosen = json::object();
  if (fs::exists(out.root / "search" / "candidates.json")) {
    json cands = read_json(out.root / "search" / "candidates.json", "search");
    if (cands.contains("chosen") && cands["chosen"].is_object() && cands["chosen"].value("seed", std::uint64_t{0}) == plan.seed)
      chosen = cands["chosen"]["exact"];
  }
  for (std::size_t i = 0; i < manifest["pieces"].size(); ++i) {
    json& pm = manifest["pieces"][i];
    const PlannedPiece& planned = plan.pieces[i];
    if (metrics[i]) {
      const PieceMetrics& m = *metrics[i];
      pm["size_across_mm"] = m.size_across;
      pm["outer_area_mm2"] = m.outer_area;
      if (chosen.contains("pieces")) {
        const json& e = chosen["pieces"][static_cast<std::size_t>(planned.index)];
        pm["search_estimate"] = {{"size_across_mm", e["size_across_mm"]}, {"outer_area_mm2", e["outer_area_mm2"]},
                                 {"size_error", std::abs(e["size_across_mm"].get<double>() / m.size_across - 1)},
                                 {"area_error", std::abs(e["outer_area_mm2"].get<double>() / m.outer_area - 1)}};
      }
    }
    pm["magnets"] = magnet_reports[i];
    if (magnet_reports[i].contains("ok") && !magnet_reports[i]["ok"].get<bool>()) {
      pm["ok"] = false;
      manifest["ok"] = false;
      pm["problems"].push_back("magnets: " + magnet_reports[i]["problems"][0].get<std::string>());
    }
    // A fused base piece is printed as part of the core: its own STL only checks the cut.
    // A sector with no material (it faces an open mouth) has no piece to print.
    pm["print"] = !(planned.base && c.at("base.fuse").get<bool>()) && planned.holds_material;
    PieceGates gates;
    gates.printed = pm["print"].get<bool>();
    gates.needs_magnets = has_core && c.at("magnets.enabled").get<bool>() && !planned.base;
    gates.k_min = mopt.k_min;
    gates.min_size_across = c.at("search.min_size_across").get<double>();
    const int found = magnet_reports[i].value("found", static_cast<int>(planned.magnets.magnets.size()));
    for (const auto& problem :
         gate_problems(report.pieces[i], metrics[i] ? metrics[i]->size_across : INFINITY, found, gates)) {
      pm["ok"] = false;
      manifest["ok"] = false;
      pm["problems"].push_back(problem);
    }
    pm["stl"] = (fs::path("stl") / (pm["name"].get<std::string>() + ".stl")).string();
    pm["scad"] = (fs::path("scad") / (pm["name"].get<std::string>() + ".scad")).string();
    for (const auto& j : render_log.value("jobs", json::array()))
      if (j["name"] == pm["name"]) pm["render"] = {{"seconds", j["seconds"]}, {"engine", j["engine"]}};
  }
  // Core and sections: printable solids too, though in no sector.
  json core = json::array();
  for (const auto& t : core_targets(out)) {
    json entry = {{"name", t}, {"stl", (fs::path("stl") / (t + ".stl")).string()}};
    if (!fs::exists(out.stl(t))) {
      entry["ok"] = false;
      entry["problems"] = {fmt::format("{} is missing: run `sherd render`", out.stl(t).string())};
    } else {
      TopologyReport r = analyze(read_mesh(out.stl(t)));
      bool good = r.closed() && r.consistently_oriented && r.volume > 0;
      entry.update({{"ok", good}, {"closed", r.closed()}, {"oriented", r.consistently_oriented}, {"volume_mm3", r.volume},
                    {"triangles", r.triangles}, {"components", r.components}});
      if (!good) entry["problems"] = {r.summary()};
    }
    say(flags, fmt::format("verify: {} {}", t, entry["ok"].get<bool>() ? "ok" : entry["problems"][0].get<std::string>()));
    if (!entry["ok"].get<bool>()) manifest["ok"] = false;
    core.push_back(entry);
  }
  manifest["core"] = core;
  std::vector<std::string> core_hole_problems = core_targets(out).empty() ? std::vector<std::string>{} : check_core_holes(all_core_holes, mopt);
  manifest["core_magnet_holes"] = {{"count", all_core_holes.size()}, {"problems", core_hole_problems}};
  for (const auto& problem : core_hole_problems) {
    say(flags, "verify: core hole: " + problem);
    manifest["ok"] = false;
  }
  write_assembly_sheet(c, out, plan);
  manifest["puzzle"] = c.name();
  manifest["pattern"] = {{"kind", plan.pattern_kind}, {"seed", plan.seed}, {"pieces", plan.pieces.size()}};
  manifest["sectors"] = {{"r_near", plan.r_near}, {"r_far", plan.r_far}, {"kerf", plan.kerf}};
  manifest["config"] = "puzzle.json";
  write_json(out.manifest(), manifest);

  for (const auto& pm : manifest["pieces"])
    say(flags, fmt::format("verify: {} {:>10.0f} mm³ {:>7} triangles {} magnets  {}{}", pm["name"].get<std::string>(),
                           pm["volume_mm3"].get<double>(), pm["triangles"].get<std::size_t>(),
                           pm["magnets"].value("found", 0), pm["ok"].get<bool>() ? "ok" : pm["problems"][0].get<std::string>(),
                           pm["print"].get<bool>()        ? ""
                           : pm["present"].get<bool>() ? " (fused to the core: print core.stl, not this one)"
                                                       : " (no material in its sector: nothing to print)"));
  for (const auto& problem : report.problems) say(flags, "verify: " + problem);
  bool ok = manifest["ok"].get<bool>();
  say(flags, fmt::format("verify: {} — pieces {:.6g} mm³, shell {:.6g} mm³ ({:.4f} % apart); {}",
                         ok ? "PASS" : "FAIL", report.pieces_volume, report.shell_volume,
                         100 * report.relative_volume_error, out.manifest().string()));
  return ok;
}

}  // namespace sherd
