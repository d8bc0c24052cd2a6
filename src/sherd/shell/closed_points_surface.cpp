#include "sherd/shell/closed_points_surface.h"

#include <CGAL/Advancing_front_surface_reconstruction.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Random.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <iterator>
#include <utility>

#include "sherd/mesh/measure.h"
#include "sherd/mesh/topology.h"
#include "sherd/shell/loop_subdivision.h"
#include "sherd/shell/offset.h"
#include "sherd/shell/shell.h"

namespace sherd {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;

// The advancing front through every point, with its default priority and bounds.
TriMesh advancing_front(const std::vector<Vec3>& points) {
  std::vector<Kernel::Point_3> pts;
  pts.reserve(points.size());
  for (const Vec3& p : points) pts.emplace_back(p.x, p.y, p.z);
  std::vector<std::array<std::size_t, 3>> facets;
  // Seeded: the Delaunay triangulation's spatial sort shuffles with CGAL's default random.
  CGAL::get_default_random() = CGAL::Random(0);
  CGAL::advancing_front_surface_reconstruction(pts.begin(), pts.end(), std::back_inserter(facets));
  TriMesh all;
  all.vertices = points;
  all.triangles.reserve(facets.size());
  for (const auto& f : facets)
    all.triangles.push_back({static_cast<std::uint32_t>(f[0]), static_cast<std::uint32_t>(f[1]),
                             static_cast<std::uint32_t>(f[2])});
  return all;
}

}  // namespace

ClosedPointsSurface closed_surface_from_points(const std::vector<Vec3>& points, double spacing,
                                               const ClosedPointsOptions& opt) {
  ClosedPointsSurface out;
  out.points = points.size();
  if (points.size() < 4 || !(spacing > 0)) return out;
  std::vector<TriMesh> parts = split_components(advancing_front(points));
  out.parts = parts.size();
  if (parts.empty()) return out;
  std::size_t kept = 0;
  for (std::size_t i = 1; i < parts.size(); ++i)
    if (parts[i].vertices.size() > parts[kept].vertices.size()) kept = i;
  TriMesh part = std::move(parts[kept]);
  out.point_share = static_cast<double>(part.vertices.size()) / static_cast<double>(points.size());
  // A hole's width: the square root of the area of a fan from its centroid across it (a
  // slit between two sheets is long and narrow: closable; a view's outline is wide).
  for (const auto& loop : boundary_loops(part)) {
    Vec3 c{0, 0, 0};
    for (std::uint32_t i : loop) c = c + part.vertices[i];
    c = c / static_cast<double>(loop.size());
    double area = 0;
    for (std::size_t i = 0; i < loop.size(); ++i)
      area += 0.5 * norm(cross(part.vertices[loop[i]] - c,
                               part.vertices[loop[(i + 1) % loop.size()]] - c));
    out.widest_hole = std::max(out.widest_hole, std::sqrt(area));
    ++out.holes;
  }
  if (out.point_share < opt.min_share || out.widest_hole > opt.max_hole * spacing) return out;
  if (signed_volume(part) < 0)
    for (auto& t : part.triangles) std::swap(t[1], t[2]);
  // Each hole capped by a fan first: the winding number's sign changes only within a few
  // voxels of the surface, so a hole wider than that would stay open in the level set.
  const TriMesh smooth = loop_subdivided(capped_copy(part), opt.subdivisions);
  LevelSetOffsets solid = winding_level_set_offsets(smooth, opt.voxel, {0}, 0);
  out.mesh = largest_part(solid.surfaces[0]);
  return out;
}

}  // namespace sherd
