#include "sherd/shell/core_layout.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "sherd/base/errors.h"
#include "sherd/mesh/measure.h"
#include "sherd/mesh/raycast.h"

namespace sherd {
namespace {

std::vector<PinSite> face_sites(const Bvh& bvh, const Box& box, double angle,
                                const CoreOptions& opt, const std::optional<MouthLoop>& mouth,
                                int face) {
  const double need = std::max(opt.pin_length / 2, opt.pin_diameter / 2) + opt.pin_skin;
  const double wedge = std::min(2 * std::numbers::pi / opt.sections, 0.49 * std::numbers::pi);
  const double r_min = std::max(opt.spindle_diameter / 2 + opt.pin_diameter / 2 + opt.pin_skin,
                                (opt.pin_length / 2 + opt.pin_diameter / 2) / std::tan(wedge));
  const double r_max = std::max({std::abs(box.min.x), std::abs(box.max.x), std::abs(box.min.y),
                                 std::abs(box.max.y)}) *
                       1.5;
  const double step = std::max(1.0, std::max(r_max, box.size().z) / 48);
  const Vec3 dir{std::cos(angle), std::sin(angle), 0};
  struct Candidate {
    PinSite site;
    double clearance;
  };
  std::vector<Candidate> candidates;
  for (double r = r_min; r <= r_max; r += step)
    for (double z = box.min.z + need; z <= box.max.z - need; z += step) {
      Vec3 p = dir * r + Vec3{0, 0, z};
      if (mouth && dot(p - mouth->centre, mouth->normal) > -need) continue;
      if (opt.flat_bottom_z && z - *opt.flat_bottom_z < need) continue;
      if (!is_inside(bvh, p)) continue;
      double d = distance_to_surface(bvh, p);
      if (d >= need) candidates.push_back({{r, z}, d});
    }
  (void)
      face;  // no room (a thin core): no pins on this face; the sections still align on the spindle
  std::vector<PinSite> chosen;
  auto deepest = std::max_element(
      candidates.begin(), candidates.end(),
      [](const Candidate& a, const Candidate& b) { return a.clearance < b.clearance; });
  if (deepest != candidates.end() && opt.pins_per_face > 0) chosen.push_back(deepest->site);
  while (static_cast<int>(chosen.size()) < opt.pins_per_face) {
    double best = 0;
    const PinSite* pick = nullptr;
    for (const Candidate& c : candidates) {
      double nearest = 1e300;
      for (const PinSite& s : chosen)
        nearest = std::min(nearest, std::hypot(c.site.radius - s.radius, c.site.z - s.z));
      if (nearest > best) best = nearest, pick = &c.site;
    }
    if (!pick || best < opt.pin_diameter + opt.pin_skin) break;  // no room for another pin
    chosen.push_back(*pick);
  }
  return chosen;
}

}  // namespace

void check_core_options(const CoreOptions& opt) {
  if (!(opt.spindle_diameter >= 0))
    throw ConfigError(fmt::format("core.spindle_diameter is {} mm; it must be >= 0 (0 = no hole)",
                                  opt.spindle_diameter));
  if (opt.sections < 2)
    throw ConfigError(fmt::format("core.sections is {}; it must be >= 2 (paper: 4)", opt.sections));
  if (!(opt.pin_diameter > 0) || !(opt.pin_length > 0) || !(opt.pin_skin >= 0))
    throw ConfigError("core.pin_diameter and core.pin_length must be > 0 and core.pin_skin >= 0");
  if (opt.pins_per_face < 0) throw ConfigError("core.pins_per_face must be >= 0");
}

CoreLayout core_layout(const ShellSurfaces& surfaces, const CoreOptions& opt) {
  check_core_options(opt);
  if (surfaces.core.triangles.empty())
    throw GeometryError("the core surface is empty; nothing to lay out");
  CoreLayout layout;
  Box outer = bounding_box(surfaces.outer);
  layout.size = 2 * std::max(norm(outer.min), norm(outer.max)) + 10;
  layout.mouth = surfaces.mouth;
  Bvh bvh = build_bvh(surfaces.core);
  Box box = bounding_box(surfaces.core);
  for (int j = 0; j < opt.sections; ++j)
    layout.sites.push_back(
        face_sites(bvh, box, 2 * std::numbers::pi * j / opt.sections, opt, surfaces.mouth, j));
  return layout;
}

}  // namespace sherd
