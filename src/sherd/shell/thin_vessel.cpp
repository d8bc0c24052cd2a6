#include "sherd/shell/thin_vessel.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "sherd/mesh/append.h"
#include "sherd/mesh/measure.h"
#include "sherd/mesh/raycast.h"
#include "sherd/mesh/topology.h"
#include "sherd/mesh/winding.h"
#include "sherd/shell/shell.h"

namespace sherd {
namespace {

// A sheet that faces another across a wall: at least this share of its area.
constexpr double kTwinShare = 1.0 / 3;
// Parts this share of the model's diagonal farther apart than the gap asked still touch.
constexpr double kTouchShare = 1e-6;

// The area-weighted mean distance from the faces of `sheet` to the surface in `to`.
double mean_distance(const TriMesh& sheet, const Bvh& to) {
  double sum = 0, area = 0;
  for (const auto& t : sheet.triangles) {
    const Vec3 &a = sheet.vertices[t[0]], &b = sheet.vertices[t[1]], &c = sheet.vertices[t[2]];
    const double w = 0.5 * norm(cross(b - a, c - a));
    sum += w * distance_to_surface(to, (a + b + c) / 3.0);
    area += w;
  }
  return area > 0 ? sum / area : 0;
}

// Whether every vertex of `part`, drawn a little towards its centre (a lid sunk level with the
// rim touches the mouth's cap), lies inside the closed `solid`.
bool wholly_inside(const TriMesh& part, const Bvh& solid) {
  Vec3 centre;
  for (const Vec3& p : part.vertices) centre += p;
  centre = centre / static_cast<double>(std::max<std::size_t>(1, part.vertices.size()));
  return std::all_of(part.vertices.begin(), part.vertices.end(),
                     [&](const Vec3& p) { return is_inside(solid, p + (centre - p) * 0.02); });
}

// Whether two closed parts touch or overlap: a vertex of one within `gap` of the other or
// inside it.
bool touching(const TriMesh& a, const Bvh& a_bvh, const TriMesh& b, const Bvh& b_bvh, double gap) {
  auto near = [gap](const TriMesh& from, const Bvh& to) {
    return std::any_of(from.vertices.begin(), from.vertices.end(), [&](const Vec3& p) {
      return distance_to_surface(to, p) <= gap || is_inside(to, p);
    });
  };
  return near(a, b_bvh) || near(b, a_bvh);
}

}  // namespace

std::optional<ThinVessel> thin_vessel_outer_wall(const TriMesh& mesh, double max_wall,
                                                 double min_solid, double gap, double min_wall) {
  std::vector<TriMesh> parts = split_components(mesh);
  if (parts.empty()) return std::nullopt;
  std::vector<double> areas;
  for (const TriMesh& p : parts) areas.push_back(surface_area(p));
  const auto vessel =
      static_cast<std::size_t>(std::max_element(areas.begin(), areas.end()) - areas.begin());
  ThinVessel out;
  std::optional<TriMesh> side;
  std::size_t twin = parts.size();  // the other sheet of a wall open at the rim
  // Both faces in one part, closed or with a scan's holes; else, open, perhaps one of two sheets.
  TriMesh closed = capped_copy(parts[vessel]);
  const double volume = signed_volume(closed), area = surface_area(closed);
  if (volume > 0 && area > 0 && 2 * volume / area < max_wall) {
    if (2 * volume / area < min_wall) return std::nullopt;
    // O inside any part (the parts' winding number 1/2 or more: a pole through a coat) is in
    // the material, however hollow the largest part.
    if (WindingNumber(mesh)(Vec3{}) >= 0.5) return std::nullopt;
    Bvh bvh = build_bvh(closed);
    if (is_inside(bvh, Vec3{}) || enclosure(bvh, Vec3{}) < 0.6) return std::nullopt;
    out.wall = 2 * volume / area;
    side = outer_side(closed);
  } else if (min_wall <= 0 && !boundary_loops(parts[vessel]).empty()) {
    const Bvh sheet = build_bvh(parts[vessel]);
    double best = -1;
    for (std::size_t i = 0; i < parts.size(); ++i) {
      if (i == vessel || areas[i] < kTwinShare * areas[vessel] || areas[i] <= best) continue;
      if (boundary_loops(parts[i]).empty()) continue;
      if (const double d = mean_distance(parts[i], sheet); d < max_wall) twin = i, best = areas[i];
    }
    if (twin == parts.size()) return std::nullopt;
    const TriMesh& a = closed;
    const TriMesh b = capped_copy(parts[twin]);
    const bool vessel_outside = std::abs(signed_volume(a)) >= std::abs(signed_volume(b));
    const TriMesh& cavity = vessel_outside ? b : a;
    if (!is_inside(build_bvh(cavity), Vec3{})) return std::nullopt;
    TriMesh both = parts[vessel];
    append_part(both, parts[twin]);
    if (enclosure(build_bvh(both), Vec3{}) < 0.6) return std::nullopt;
    out.wall = mean_distance(parts[vessel_outside ? twin : vessel],
                             vessel_outside ? sheet : build_bvh(parts[twin]));
    side = parts[vessel_outside ? vessel : twin];
    if (signed_volume(vessel_outside ? a : b) < 0)  // a sheet scanned facing in
      for (auto& t : side->triangles) std::swap(t[1], t[2]);
    out.open_sheets = true;
  } else {
    return std::nullopt;
  }
  if (!side) return std::nullopt;
  TriMesh solid = capped_copy(*side);
  if (signed_volume(solid) <= 0 || 2 * signed_volume(solid) / surface_area(solid) < min_solid)
    return std::nullopt;
  out.outer_faces = side->triangles.size();
  out.outer = std::move(*side);
  const Bvh inside = build_bvh(solid);
  // Parts that touch the vessel, or a part that does (a knob on a lid on the rim), within `gap`
  // are joined to it; a part apart (a lid modelled off its rim) would be a loose solid.
  const double touch = gap + kTouchShare * norm(bounding_box(mesh).size());
  std::vector<std::size_t> outside;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    if (i == vessel || i == twin) continue;
    if (wholly_inside(parts[i], inside))
      ++out.inside_parts;
    else
      outside.push_back(i);
  }
  std::vector<TriMesh> joined{solid};
  std::vector<Bvh> joined_bvh;
  joined_bvh.push_back(build_bvh(solid));
  for (bool grew = true; grew;) {
    grew = false;
    for (auto it = outside.begin(); it != outside.end();) {
      const Bvh part = build_bvh(parts[*it]);
      bool touches = false;
      for (std::size_t k = 0; k < joined.size() && !touches; ++k)
        touches = touching(parts[*it], part, joined[k], joined_bvh[k], touch);
      if (!touches) {
        ++it;
        continue;
      }
      append_part(out.outer, parts[*it]);
      ++out.other_parts;
      joined.push_back(parts[*it]);
      joined_bvh.push_back(part);
      it = outside.erase(it);
      grew = true;
    }
  }
  out.apart_parts = outside.size();
  return out;
}

}  // namespace sherd
