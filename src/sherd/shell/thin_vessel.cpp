#include "sherd/shell/thin_vessel.h"

#include <algorithm>
#include <cstdint>
#include <vector>

#include "sherd/mesh/append.h"
#include "sherd/mesh/measure.h"
#include "sherd/mesh/raycast.h"
#include "sherd/mesh/topology.h"
#include "sherd/shell/shell.h"

namespace sherd {

std::optional<ThinVessel> thin_vessel_outer_wall(const TriMesh& mesh, double max_wall,
                                                 double min_solid) {
  std::vector<TriMesh> parts = split_components(mesh);
  if (parts.empty()) return std::nullopt;
  std::vector<double> areas;
  for (const TriMesh& p : parts) areas.push_back(surface_area(p));
  const auto vessel =
      static_cast<std::size_t>(std::max_element(areas.begin(), areas.end()) - areas.begin());
  TriMesh closed = capped_copy(parts[vessel]);
  const double volume = signed_volume(closed), area = surface_area(closed);
  if (volume <= 0 || area <= 0 || 2 * volume / area >= max_wall) return std::nullopt;
  Bvh bvh = build_bvh(closed);
  if (is_inside(bvh, Vec3{}) || enclosure(bvh, Vec3{}) < 0.6) return std::nullopt;
  std::optional<TriMesh> side = outer_side(closed);
  if (!side) return std::nullopt;
  TriMesh solid = capped_copy(*side);
  if (2 * signed_volume(solid) / surface_area(solid) < min_solid) return std::nullopt;
  ThinVessel out;
  out.wall = 2 * volume / area;
  out.outer_faces = side->triangles.size();
  out.outer = std::move(*side);
  for (std::size_t i = 0; i < parts.size(); ++i) {
    if (i == vessel) continue;
    append_part(out.outer, parts[i]);
    ++out.other_parts;
  }
  return out;
}

}  // namespace sherd
