#include "sherd/shell/core_layout.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <tuple>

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

// Whether p is kept by the core's clips: below the mouth plane and above the flat bottom.
bool kept(const Vec3& p, const CoreOptions& opt, const std::optional<MouthLoop>& mouth) {
  if (mouth && dot(p - mouth->centre, mouth->normal) > 0) return false;
  return !(opt.flat_bottom_z && p.z < *opt.flat_bottom_z);
}

// The core's z extent, clipped as the core .scad clips it.
std::pair<double, double> kept_z_range(const TriMesh& core, const CoreOptions& opt,
                                       const std::optional<MouthLoop>& mouth) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const Vec3& v : core.vertices)
    if (kept(v, opt, mouth)) lo = std::min(lo, v.z), hi = std::max(hi, v.z);
  if (opt.flat_bottom_z) lo = std::max(lo, *opt.flat_bottom_z);
  return {lo, hi};
}

// Of the candidates (point, clearance), the deepest, then each next the farthest from
// those chosen, while it stays min_gap away; at most `count`.
std::vector<Vec3> spread_sites(const std::vector<std::pair<Vec3, double>>& candidates, int count,
                               double min_gap) {
  std::vector<Vec3> chosen;
  auto deepest = std::max_element(candidates.begin(), candidates.end(),
                                  [](const auto& a, const auto& b) { return a.second < b.second; });
  if (deepest == candidates.end() || count <= 0) return chosen;
  chosen.push_back(deepest->first);
  while (static_cast<int>(chosen.size()) < count) {
    double best = 0;
    const Vec3* pick = nullptr;
    for (const auto& c : candidates) {
      double nearest = 1e300;
      for (const Vec3& q : chosen) nearest = std::min(nearest, distance(c.first, q));
      if (nearest > best) best = nearest, pick = &c.first;
    }
    if (!pick || best < min_gap) break;
    chosen.push_back(*pick);
  }
  return chosen;
}

// Pin sites on the cut plane z within wedge k: vertical holes of pin_length with
// material all round them, clear of the wedge's planes, the spindle and the keepouts.
std::vector<std::array<double, 2>> cut_sites(const Bvh& bvh, double z, int k, double r_max,
                                             const CoreOptions& opt,
                                             const std::optional<MouthLoop>& mouth,
                                             const std::vector<Keepout>& keep_clear) {
  const double need = std::max(opt.pin_length / 2, opt.pin_diameter / 2) + opt.pin_skin;
  const double side = opt.pin_diameter / 2 + opt.pin_skin;  // from the wedge's planes
  const double a0 = 2 * std::numbers::pi * k / opt.sections,
               a1 = 2 * std::numbers::pi * (k + 1) / opt.sections;
  const double step = std::max(1.0, r_max / 48);
  std::vector<std::pair<Vec3, double>> candidates;
  for (double r = opt.spindle_diameter / 2 + side; r <= r_max; r += step)
    for (double a = a0; a <= a1; a += step / r) {
      if (r * std::sin(std::min(a - a0, std::numbers::pi / 2)) < side ||
          r * std::sin(std::min(a1 - a, std::numbers::pi / 2)) < side)
        continue;
      const Vec3 p{r * std::cos(a), r * std::sin(a), z};
      if (mouth && dot(p - mouth->centre, mouth->normal) > -need) continue;
      if (opt.flat_bottom_z && z - *opt.flat_bottom_z < need) continue;
      if (!is_inside(bvh, p)) continue;
      const double d = distance_to_surface(bvh, p);
      if (d < need) continue;
      const Vec3 lo = p - Vec3{0, 0, opt.pin_length / 2}, hi = p + Vec3{0, 0, opt.pin_length / 2};
      const bool clear = std::all_of(keep_clear.begin(), keep_clear.end(), [&](const Keepout& o) {
        return segment_distance(lo, hi, o.a, o.b) >= opt.pin_diameter / 2 + o.radius + opt.pin_skin;
      });
      if (clear) candidates.push_back({p, d});
    }
  std::vector<std::array<double, 2>> out;
  for (const Vec3& p : spread_sites(candidates, opt.pins_per_face, opt.pin_diameter + opt.pin_skin))
    out.push_back({p.x, p.y});
  return out;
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
  if (opt.tiers < 0 || opt.tiers > 64)
    throw ConfigError(fmt::format("core.tiers is {}; it must be 1 to 64, or \"auto\"", opt.tiers));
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
  std::tie(layout.z_min, layout.z_max) = kept_z_range(surfaces.core, opt, surfaces.mouth);
  if (!(layout.z_min < layout.z_max))
    throw GeometryError(
        "the core lies wholly beyond the scan's mouth plane (or below core.flat_bottom), so "
        "nothing of it is kept; check the scan's open boundary in a mesh editor");
  layout.tiers = opt.tiers;
  if (layout.tiers == 0) {
    layout.tiers = fitting_tiers(surfaces.core, opt, surfaces.mouth);
    if (layout.tiers > kMaxCoreTiers)
      layout.tiers = 1;  // too wide: tiers do not help (print says so)
  }
  return layout;
}

int fitting_tiers(const TriMesh& core, const CoreOptions& opt,
                  const std::optional<MouthLoop>& mouth) {
  const auto [z_lo, z_hi] = kept_z_range(core, opt, mouth);
  std::array<double, 3> bed{opt.bed[0] - 2 * opt.bed_margin, opt.bed[1] - 2 * opt.bed_margin,
                            opt.bed[2]};
  std::sort(bed.begin(), bed.end());
  const int wedges = std::max(1, opt.sections);
  for (int tiers = 1; tiers <= kMaxCoreTiers; ++tiers) {
    const double h = (z_hi - z_lo) / tiers, shift = h * kTierCutShift;
    // Per wedge and tier: the box of the wedge's vertices in its own frame (u along its
    // first cut plane, v across it), the cut planes included.
    std::vector<std::array<double, 4>> box(static_cast<std::size_t>(wedges * tiers),
                                           {0, 0, 0, 0});  // u_lo, u_hi, v_lo, v_hi
    for (const Vec3& p : core.vertices) {
      if (!kept(p, opt, mouth)) continue;
      double a = std::atan2(p.y, p.x);
      if (a < 0) a += 2 * std::numbers::pi;
      const int k = std::min(wedges - 1, static_cast<int>(a / (2 * std::numbers::pi / wedges)));
      const double a0 = 2 * std::numbers::pi * k / wedges;
      const double u = p.x * std::cos(a0) + p.y * std::sin(a0),
                   v = -p.x * std::sin(a0) + p.y * std::cos(a0);
      // Every tier the vertex may fall in once the cuts have moved by up to `shift`.
      for (int t = 0; t < tiers; ++t) {
        if (p.z < z_lo + t * h - shift || p.z > z_lo + (t + 1) * h + shift) continue;
        auto& b = box[static_cast<std::size_t>(t * wedges + k)];
        b = {std::min(b[0], u), std::max(b[1], u), std::min(b[2], v), std::max(b[3], v)};
      }
    }
    bool fits = true;
    for (const auto& b : box) {
      std::array<double, 3> size{b[1] - b[0], b[3] - b[2], h + (tiers > 1 ? 2 * shift : 0)};
      std::sort(size.begin(), size.end());
      for (int i = 0; i < 3; ++i)
        fits = fits && size[static_cast<std::size_t>(i)] <= bed[static_cast<std::size_t>(i)];
    }
    if (fits) return tiers;
  }
  return kMaxCoreTiers + 1;
}

std::vector<TierCut> core_tier_cuts(const TriMesh& core, const CoreLayout& layout,
                                    const CoreOptions& opt, const std::vector<Keepout>& keep_clear,
                                    std::vector<std::string>& notes) {
  std::vector<TierCut> cuts;
  if (layout.tiers <= 1) return cuts;
  const double h = (layout.z_max - layout.z_min) / layout.tiers;
  auto clear_at = [&](double z) {
    for (const Keepout& o : keep_clear) {
      if ((o.a.z - z) * (o.b.z - z) <= 0) return false;
      if (std::min(std::abs(o.a.z - z), std::abs(o.b.z - z)) < o.radius + opt.pin_skin)
        return false;
    }
    for (const auto& face : layout.sites)
      for (const PinSite& s : face)
        if (std::abs(s.z - z) < opt.pin_diameter / 2 + opt.pin_skin) return false;
    return true;
  };
  // The vertical faces' pins, as keepouts of the cut's pins too.
  std::vector<Keepout> keep = keep_clear;
  for (std::size_t j = 0; j < layout.sites.size(); ++j) {
    const double a = 2 * std::numbers::pi * static_cast<double>(j) / opt.sections;
    const Vec3 along{std::cos(a), std::sin(a), 0}, across{-std::sin(a), std::cos(a), 0};
    for (const PinSite& s : layout.sites[j]) {
      const Vec3 p = along * s.radius + Vec3{0, 0, s.z};
      keep.push_back({p - across * (opt.pin_length / 2), p + across * (opt.pin_length / 2),
                      opt.pin_diameter / 2});
    }
  }
  Bvh bvh = build_bvh(core);
  Box box = bounding_box(core);
  const double r_max = std::max({std::abs(box.min.x), std::abs(box.max.x), std::abs(box.min.y),
                                 std::abs(box.max.y)}) *
                       1.5;
  for (int i = 1; i < layout.tiers; ++i) {
    const double nominal = layout.z_min + h * i;
    double z = nominal;
    bool found = false;
    for (double d = 0; d <= h * kTierCutShift && !found; d += 0.5)
      for (double sign : {-1.0, 1.0})
        if (!found && clear_at(nominal + sign * d)) z = nominal + sign * d, found = true;
    if (!found)
      notes.push_back(fmt::format(
          "the core's tier cut at z = {:.1f} mm crosses a magnet hole or an alignment pin: no "
          "height within an eighth of a tier is clear of them (core.tiers, core.pin_diameter)",
          nominal));
    TierCut cut;
    cut.z = z;
    for (int k = 0; k < opt.sections; ++k)
      cut.sites.push_back(cut_sites(bvh, z, k, r_max, opt, layout.mouth, keep));
    cuts.push_back(std::move(cut));
  }
  return cuts;
}

}  // namespace sherd
