#include "sherd/pipeline/auto_height.h"

#include <fmt/format.h>

#include <algorithm>
#include <optional>

#include "sherd/mesh/measure.h"
#include "sherd/mesh/raycast.h"
#include "sherd/mesh/topology.h"
#include "sherd/pipeline/options.h"
#include "sherd/pipeline/solidify.h"
#include "sherd/pipeline/stage_util.h"
#include "sherd/search/bed_height.h"
#include "sherd/search/metrics.h"

namespace sherd {
namespace {

// The most parts whose points outer_points tests against each other.
constexpr std::size_t kMostJoinedParts = 16;

// The sample's points (surface_points) on closed parts joined into one solid: each part's share
// of them by its area, less those inside another part (the union's surface is what is cut).
std::vector<Vec3> outer_points(const std::vector<TriMesh>& parts) {
  double whole = 0;
  std::vector<double> area;
  std::vector<Bvh> bvh;
  for (const TriMesh& part : parts) {
    area.push_back(surface_area(part));
    whole += area.back();
    bvh.push_back(build_bvh(part));
  }
  std::vector<Vec3> points;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    const int count = std::max(50, static_cast<int>(2000 * area[i] / std::max(whole, 1e-300)));
    for (const Vec3& p : surface_points(parts[i], count)) {
      bool inside = false;
      for (std::size_t j = 0; j < parts.size() && !inside; ++j)
        inside = j != i && is_inside(bvh[j], p);
      if (!inside) points.push_back(p);
    }
  }
  return points;
}

std::string lying(const BedFit& fit, double scale) {
  return fmt::format("{:.0f} x {:.0f} x {:.0f} mm", fit.width * scale, fit.depth * scale,
                     fit.height * scale);
}

}  // namespace

double height_for_print_bed(const Config& c, const RunFlags& flags, const TriMesh& framed,
                            bool height_auto) {
  const double height = mesh_height(c);
  // A height given is kept: the sample is rough (a fixed pattern.seed or the print stage's layout
  // may fit where the sampled patterns do not: the 6-piece closed urn), so the search and verify
  // decide.
  if (!height_auto) return height;
  const PrintOptions print = print_options(c);
  HeightRule rule;
  rule.bed = print.bed;
  rule.margin = print.margin;
  rule.thickness = c.at("shell.thickness").get<double>();
  rule.need = c.at("search.min_size_across").get<double>();
  rule.pieces = c.at("pattern.pieces").get<int>();
  rule.fewest = std::min(3, rule.pieces);
  rule.height_auto = height_auto;
  rule.max_height = std::max(c.at("mesh.max_height").get<double>(), kAutoHeight);
  // O as prepare puts it: the box centre, or for a closed solid whose box centre lies outside it
  // (a figure between its legs) or so near its surface that the core there has no room for
  // magnets, the interior point farthest from its surface.
  TriMesh mesh = framed;
  // A model of separate parts: the solid prepare keeps is sampled (the pieces are its). Its
  // repair keeps the largest part alone (a spider's body: the sample on all its legs lowered it to
  // 150 mm, 7 pieces), or all of them when they are closed, joined by their winding number (a
  // figure of overlapping parts): then the points of a part inside another are not its surface.
  bool joined = false;  // closed parts joined into one solid
  if (split_components(mesh).size() > 1) {
    if (std::optional<TriMesh> part = part_solidified(c, mesh)) {
      const double whole = surface_area(mesh);
      stage::say(flags, fmt::format("prepare: mesh.height \"auto\": its pieces sampled on the part "
                                    "prepare keeps, {:.0f} % of its surface",
                                    whole > 0 ? 100 * surface_area(*part) / whole : 0.0));
      mesh = std::move(*part);
    } else {
      joined = true;
    }
  }
  const nlohmann::json& centre = c.at("mesh.centre");
  const TopologyReport topology = analyze(mesh);
  // A solid closed but for a few gaps (open edges under 1 % of its edges) or non-manifold edges
  // (a modelled figure's), not a thin-walled vessel (its mean wall 2 V / A under 0.9 times the
  // shell, as prepare tells them apart): rays from O enter and leave it in turn.
  const double area = surface_area(mesh);
  const bool closed = topology.volume > 0 &&
                      topology.boundary_edges * 200 <= 3 * topology.triangles && area > 0 &&
                      2 * topology.volume / area > 0.9 * rule.thickness;
  std::optional<Bvh> bvh;
  if (!centre.is_array() && closed) {
    bvh = build_bvh(mesh);
    const MagnetOptions m = magnet_options(c);
    const double room = rule.thickness + c.at("shell.clearance").get<double>() + m.height +
                        m.depth_clearance + m.skin;
    if (centre == "interior" || !is_inside(*bvh, Vec3{0, 0, 0}) ||
        (c.at("magnets.enabled").get<bool>() && distance_to_surface(*bvh, Vec3{0, 0, 0}) < room)) {
      const Vec3 o = farthest_interior_point(mesh, *bvh);
      for (Vec3& v : mesh.vertices) v -= o;
      bvh = build_bvh(mesh);
    }
  }
  // A closed solid's rays from O, for the width of the core O sees.
  std::optional<ShellGrid> grid;
  if (bvh) grid = make_shell_grid(mesh, *bvh, MetricOptions{}.grid, 0.02, 2);
  if (grid) {
    // The core O sees ends, along every ray, the inset inside where the ray first leaves the
    // artefact.
    const MagnetOptions m = magnet_options(c);
    rule.inset = rule.thickness + c.at("shell.clearance").get<double>();
    if (c.at("magnets.enabled").get<bool>())
      rule.magnet_core_width = core_width_for_magnets(m.diameter, m.edge_margin);
    Box core;
    for (std::size_t i = 0; i < grid->dir.size(); ++i)
      if (grid->first[i] < grid->first[i + 1]) {
        const double out = grid->intervals[static_cast<std::size_t>(grid->first[i])].second;
        if (out > rule.inset) {
          const Vec3 p = normalized(grid->dir[i]) * (out - rule.inset);
          core.min = {std::min(core.min.x, p.x), std::min(core.min.y, p.y),
                      std::min(core.min.z, p.z)};
          core.max = {std::max(core.max.x, p.x), std::max(core.max.y, p.y),
                      std::max(core.max.z, p.z)};
        }
      }
    if (!core.empty()) rule.core_width = std::min({core.size().x, core.size().y, core.size().z});
  }
  if (c.at("core.sections").is_number() && c.at("core.sections").get<int>() == 4) {
    const Box box = bounding_box(mesh);
    rule.core_scale = core_section_scale(
        std::max(-box.min.x, box.max.x), std::max(-box.min.y, box.max.y),
        rule.thickness + c.at("shell.clearance").get<double>(), rule.bed, rule.margin);
  }
  const CountFactory factory = [&c](int pieces, std::uint64_t seed) {
    Config copy = c;
    copy.values["pattern"]["seed"] = seed;
    copy.values["pattern"]["pieces"] = pieces;
    copy.values["pattern"]["rotation"] = "none";
    return make_pattern(copy);
  };
  // Each point is tested against every other part: a few parts (a figure's), not a scan's
  // hundreds of specks kept (repair.keep_all_components).
  std::vector<TriMesh> parts = joined ? split_components(mesh) : std::vector<TriMesh>{};
  const HeightForBed h =
      height_for_bed(parts.size() > 1 && parts.size() <= kMostJoinedParts ? outer_points(parts)
                                                                          : surface_points(mesh),
                     height, factory, rule);
  const std::string bed =
      fmt::format("{:g} x {:g} x {:g} mm print.bed", print.bed.x, print.bed.y, print.bed.z);
  const std::string sampled =
      fmt::format("{} patterns sampled on the surface in {:.1f} s", h.sampled, h.seconds);
  if (h.height == height) {
    if (height_auto && h.grown > 0)
      stage::say(flags, fmt::format("prepare: mesh.height \"auto\": {:g} mm for now; too small "
                                    "there for {:g} mm pieces, it may grow to {:g} mm, where the "
                                    "best pattern of {} pieces wide enough has a piece of about {} "
                                    "lying its best way (the {}; {})",
                                    height, rule.need, h.grown, h.pieces,
                                    lying(h.largest, h.grown / height), bed, sampled));
    else if (height_auto)
      stage::say(flags, fmt::format("prepare: mesh.height \"auto\": {:g} mm: a pattern of {} "
                                    "pieces fits the {} (its largest piece about {} lying its best "
                                    "way; {})",
                                    height, h.pieces, bed, lying(h.largest, 1), sampled));
    return height;
  }
  if (h.height > 0) {
    stage::say(flags, fmt::format(
                          "prepare: mesh.height \"auto\": {:g} mm, not {:g}: there the best "
                          "pattern of {} pieces has a piece of about {} lying its best way, "
                          "larger than the {}; at {:g} mm it fits ({})",
                          h.height, height, h.pieces, lying(h.largest, 1), bed, h.height, sampled));
    return h.height;
  }
  if (h.grown > 0)
    throw NoCountPasses(
        fmt::format("prepare: no height fits both: at {:g} mm, where {} pieces would be {:g} mm "
                    "across, the best pattern has a piece of about {} lying its best way, larger "
                    "than the {}; set print.bed to your printer's, or a smaller "
                    "search.min_size_across",
                    h.grown, rule.fewest, rule.need, lying(h.largest, h.grown / height), bed),
        Remedy{}, "its pieces are larger than print.bed");
  throw NoCountPasses(
      fmt::format("prepare: no height fits both: at {:g} mm every pattern of {} to {} pieces has a "
                  "piece larger than the {} (at best about {} lying its best way), and lower its "
                  "pieces are narrower than {:g} mm; set print.bed to your printer's, or a "
                  "smaller search.min_size_across",
                  height, rule.fewest, rule.pieces, bed, lying(h.largest, 1), rule.need),
      Remedy{}, "its pieces are larger than print.bed");
}

}  // namespace sherd
