#include "sherd/pipeline/auto_height.h"

#include <fmt/format.h>

#include "sherd/mesh/raycast.h"
#include "sherd/pipeline/options.h"
#include "sherd/pipeline/stage_util.h"
#include "sherd/search/bed_height.h"

namespace sherd {
namespace {

std::string lying(const BedFit& fit, double scale) {
  return fmt::format("{:.0f} x {:.0f} x {:.0f} mm", fit.width * scale, fit.depth * scale,
                     fit.height * scale);
}

}  // namespace

double height_for_print_bed(const Config& c, const RunFlags& flags, const TriMesh& framed,
                            bool height_auto) {
  const double height = mesh_height(c);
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
  // (a figure between its legs), the interior point farthest from its surface.
  TriMesh mesh = framed;
  const nlohmann::json& centre = c.at("mesh.centre");
  if (!centre.is_array()) {
    const Bvh bvh = build_bvh(mesh);
    if (centre == "interior" || !is_inside(bvh, Vec3{0, 0, 0})) {
      const Vec3 o = farthest_interior_point(mesh, bvh);
      for (Vec3& v : mesh.vertices) v -= o;
    }
  }
  const CountFactory factory = [&c](int pieces, std::uint64_t seed) {
    Config copy = c;
    copy.values["pattern"]["seed"] = seed;
    copy.values["pattern"]["pieces"] = pieces;
    copy.values["pattern"]["rotation"] = "none";
    return make_pattern(copy);
  };
  const HeightForBed h = height_for_bed(surface_points(mesh), height, factory, rule);
  const std::string bed =
      fmt::format("{:g} x {:g} x {:g} mm print.bed", print.bed.x, print.bed.y, print.bed.z);
  const std::string sampled =
      fmt::format("{} patterns sampled on the surface in {:.1f} s", h.sampled, h.seconds);
  if (h.height == height) {
    if (height_auto)
      stage::say(flags, fmt::format("prepare: mesh.height \"auto\": {:g} mm: a pattern of {} "
                                    "pieces fits the {} ({})",
                                    height, h.pieces, bed, sampled));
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
  if (!height_auto)
    throw NoCountPasses(
        fmt::format("prepare: at {:g} mm tall every pattern sampled has a piece too large for the "
                    "{} (at best about {} lying its best way; fewer pieces are larger): set "
                    "print.bed to your printer's, or a lower mesh.height (\"auto\" picks one)",
                    height, bed, lying(h.largest, 1)),
        Remedy{}, "its pieces are larger than print.bed");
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
