#include "sherd/verify/puzzle_check.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "sherd/base/errors.h"
#include "sherd/base/parallel.h"
#include "sherd/mesh/measure.h"
#include "sherd/mesh/raycast.h"
#include "sherd/mesh/read_mesh.h"
#include "sherd/puzzle/magnet_plan.h"

namespace sherd {
namespace {

CoreCheck check_core_stl(const std::string& name, const std::filesystem::path& stl,
                         const PuzzleCheckOptions& opt, bool printed) {
  CoreCheck c;
  c.name = name;
  if (!std::filesystem::exists(stl)) {
    c.problems = {fmt::format("{} is missing: run `sherd render`", stl.string())};
    return c;
  }
  c.present = true;
  const TriMesh mesh = read_mesh(stl);
  c.topology = analyze(mesh);
  const TopologyReport& r = c.topology;
  if (!(r.closed() && r.consistently_oriented && r.volume > 0 && r.flat_triangles == 0))
    c.problems = {r.summary()};
  if (printed && opt.bed && !mesh.vertices.empty()) {
    c.bed_fit = best_bed_fit(mesh.vertices, {}, *opt.bed, opt.bed_margin);
    if (std::string p = bed_problem(*c.bed_fit, *opt.bed, opt.bed_margin,
                                    "more core.sections, or core.tiers \"auto\"");
        !p.empty())
      c.problems.push_back(p);
  }
  return c;
}

// "X.stl is older than X.scad: ..." when the STL was not rendered from the .scad as it is now.
std::optional<std::string> out_of_date(const std::filesystem::path& stl,
                                       const std::filesystem::path& scad) {
  std::error_code e1, e2;
  const auto t_stl = std::filesystem::last_write_time(stl, e1);
  const auto t_scad = std::filesystem::last_write_time(scad, e2);
  if (e1 || e2 || t_stl >= t_scad) return std::nullopt;
  return fmt::format(
      "{} is older than {}: run `sherd render` (the STL is not what the .scad now says)",
      stl.filename().string(), scad.filename().string());
}

}  // namespace

std::string bed_problem(const BedFit& fit, const Bed& bed, double margin, const std::string& fix) {
  if (fit.misfit <= 1) return "";
  return fmt::format(
      "does not fit print.bed: {:.0f} x {:.0f} x {:.0f} mm lying its best way, the bed {:g} x {:g} "
      "x {:g} mm less {:g} mm margins (print.margin); set print.bed to your printer's if it is "
      "larger, or {}",
      fit.width, fit.depth, fit.height, bed.x, bed.y, bed.z, margin, fix);
}

bool PuzzleCheck::ok() const {
  if (!report.ok() || !core_hole_problems.empty()) return false;
  for (const PieceVerdict& p : pieces)
    if (!p.problems.empty()) return false;
  for (const CoreCheck& c : core)
    if (!c.ok()) return false;
  return true;
}

PuzzleCheck check_puzzle(const Plan& plan, const Pattern& pattern, const TriMesh& shell,
                         const std::function<std::filesystem::path(const std::string&)>& stl_of,
                         const std::vector<std::string>& core_targets,
                         const PuzzleCheckOptions& opt) {
  // Magnet holes first: what they measure removed goes back into the volume sum.
  const Bvh shell_bvh = build_bvh(shell);
  const MagnetOptions& mopt = opt.magnets;
  MagnetPlan mp;
  for (const auto& p : plan.pieces) {
    mp.pieces.push_back(p.magnets);
    if (p.base) mp.base.push_back(p.index);
  }
  const std::vector<HoleCylinder> all_core_holes = core_holes(mp, mopt);
  const double shell_clearance = clearance_at_origin(shell_bvh);
  const PointSet shell_vertices(shell.vertices);
  const bool has_core = !core_targets.empty();
  // The core the pieces must come off (before its holes): none for a given shell.
  std::optional<Bvh> core_bvh;
  if (has_core && !opt.core_surface.empty() && std::filesystem::exists(opt.core_surface)) {
    try {
      core_bvh = build_bvh(read_mesh(opt.core_surface));
    } catch (const InputError&) {  // a broken core surface: the core's own checks say so
    }
  }

  // Each piece's STL is read once and checked on its own thread: its shape,
  // its magnet holes and the size measures.
  const std::size_t n = plan.pieces.size();
  std::vector<PieceSpec> specs(n);
  std::vector<PieceCheck> checks(n);
  PuzzleCheck out;
  out.pieces.resize(n);
  parallel_for(n, 0, [&](std::size_t i) {
    const PlannedPiece& p = plan.pieces[i];
    PieceSpec spec{p.name, stl_of(p.name), p.outline, p.holds_material};
    for (const Handover& h : plan.handovers)
      if (h.to == static_cast<int>(i)) spec.also_in.push_back(plan.pieces.at(h.from).outline);
    PieceVerdict& v = out.pieces[i];
    v.magnets.planned = p.magnets.planned;
    v.magnets.placed = p.magnets.magnets.size();
    v.magnets.base = p.base;
    v.magnets.engraved = !p.engraving.empty();
    for (const auto& problem : p.magnets.problems) v.magnets.problems.push_back("plan: " + problem);
    std::optional<TriMesh> mesh;
    try {
      if (std::filesystem::exists(spec.stl)) mesh = read_mesh(spec.stl);
    } catch (const InputError&) {
    }
    if (!mesh) {
      checks[i] = check_piece(spec, opt.verify);  // says what is wrong with the file
    } else {
      if (p.holds_material && !mopt.paper_construction) {
        MagnetCheckOptions mco;
        mco.shell_clearance_at_origin = shell_clearance;
        mco.shell_vertices = &shell_vertices;
        mco.also_in = spec.also_in;
        for (const Handover& h : plan.handovers)
          if (h.from == static_cast<int>(i) || h.to == static_cast<int>(i))
            for (const HandoverBox& b : h.boxes) mco.boxes.push_back({b.outline, b.r0, b.r1});
        if (!p.engraving.empty())
          mco.allowed.push_back({p.engraving_centre, p.engraving_radius + 0.01});
        MagnetCheck mc = check_magnets(p.name, *mesh, shell_bvh, p.outline, plan.kerf,
                                       piece_holes(p.magnets, mopt), all_core_holes, mopt, mco);
        for (const auto& h : mc.holes) spec.removed_volume += h.removed_volume;
        for (const auto& problem : mc.problems) v.magnets.problems.push_back(problem);
        v.magnets.measured = std::move(mc);
      }
      checks[i] = check_piece_mesh(spec, *mesh, opt.verify);
      const bool printed = !(p.base && opt.fused_base) && p.holds_material;
      if (core_bvh && printed && !mesh->vertices.empty())
        v.pull_off_share = pull_off_share(mesh->vertices, *core_bvh);
      if (opt.bed && printed && !mesh->vertices.empty())
        v.bed_fit = best_bed_fit(mesh->vertices, radial_directions(mesh->vertices), *opt.bed,
                                 opt.bed_margin);
      v.metrics = measure_piece_stl(*mesh, pattern.fragments.at(static_cast<std::size_t>(p.index)));
    }
    specs[i] = std::move(spec);
  });
  out.report = sum_up(specs, std::move(checks), signed_volume(shell), opt.verify);

  for (std::size_t i = 0; i < n; ++i) {
    const PlannedPiece& planned = plan.pieces[i];
    PieceVerdict& v = out.pieces[i];
    if (v.magnets.measured && !v.magnets.measured->ok())
      v.problems.push_back("magnets: " + v.magnets.problems.at(0));
    // A fused base piece is printed as part of the core: its own STL only checks the cut.
    // A sector with no material (it faces an open mouth) has no piece to print.
    v.print = !(planned.base && opt.fused_base) && planned.holds_material;
    if (opt.scad_of)
      if (auto stale = out_of_date(stl_of(planned.name), opt.scad_of(planned.name)))
        v.problems.push_back(*stale);
    if (v.print && v.pull_off_share >= kPullOffTolerance)
      (opt.require_pull_off ? v.problems : v.warnings)
          .push_back(fmt::format(
              "cannot be pulled off the core: whichever way it is pulled (within 60 degrees of its "
              "middle), {:.0f} % of it runs into the core, so it wraps around a part of the core; "
              "{}",
              100 * v.pull_off_share,
              opt.star_shaped_core ? "try another pattern.seed or fewer pattern.pieces"
                                   : "core.star_shaped = true cuts such core parts away"));
    if (v.print && v.bed_fit)
      if (std::string p = bed_problem(*v.bed_fit, *opt.bed, opt.bed_margin,
                                      "a lower mesh.height, or more pattern.pieces");
          !p.empty())
        v.problems.push_back(p);
    PieceGates gates;
    gates.printed = v.print;
    gates.needs_magnets = has_core && opt.magnets_enabled && !planned.base;
    gates.k_min = mopt.k_min;
    gates.min_size_across = opt.min_size_across;
    gates.max_elongation = opt.max_elongation;
    const int found =
        v.magnets.measured ? v.magnets.measured->found : static_cast<int>(v.magnets.placed);
    PieceShape shape;
    if (v.metrics)  // a convex piece's size across says it all; a ragged one can be a sliver
      shape = {v.metrics->size_across, v.metrics->width,
               v.metrics->convex ? 0 : v.metrics->elongation};
    for (const auto& problem : gate_problems(out.report.pieces[i], shape, found, gates))
      v.problems.push_back(problem);
  }
  // Core and sections: printable solids too, though in no sector.
  // `sherd print` prints the sections, or the whole core when it is not cut into any.
  const bool sections = std::any_of(core_targets.begin(), core_targets.end(), [](const auto& t) {
    return t.find("section") != std::string::npos;
  });
  for (const auto& t : core_targets) {
    const bool printed = !sections || t.find("section") != std::string::npos;
    out.core.push_back(check_core_stl(t, stl_of(t), opt, printed));
    if (opt.scad_of && out.core.back().present)
      if (auto stale = out_of_date(stl_of(t), opt.scad_of(t)))
        out.core.back().problems.push_back(*stale);
  }
  out.core_holes = all_core_holes.size();
  if (has_core) out.core_hole_problems = check_core_holes(all_core_holes, mopt);
  const bool has_core_stl =
      std::find(core_targets.begin(), core_targets.end(), "core") != core_targets.end();
  if (has_core_stl && !all_core_holes.empty() && !opt.core_surface.empty() &&
      std::filesystem::exists(opt.core_surface) && std::filesystem::exists(stl_of("core"))) {
    try {
      out.core_hole_depths =
          core_hole_depths(all_core_holes, read_mesh(opt.core_surface), read_mesh(stl_of("core")));
    } catch (const InputError&) {  // a broken core STL is already a core problem
    }
    const double want = mopt.height + mopt.depth_clearance;
    for (std::size_t i = 0; i < out.core_hole_depths.size(); ++i) {
      const double d = out.core_hole_depths[i];
      if (d < 0)
        out.core_hole_problems.push_back(
            fmt::format("core hole {}: not found in core.stl along its axis", i + 1));
      else if (d < want - 0.05 || d > want + kDepthTolerance)
        out.core_hole_problems.push_back(
            fmt::format("core hole {}: {:.2f} mm deep below the core's face, need {:.1f} to {:.1f}",
                        i + 1, d, want, want + kDepthTolerance));
    }
  }
  return out;
}

}  // namespace sherd
