#include "sherd/shell/wrapped_points_surface.h"

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Orthogonal_k_neighbor_search.h>
#include <CGAL/Search_traits_3.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/alpha_wrap_3.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <utility>

#include "sherd/mesh/measure.h"
#include "sherd/shell/loop_subdivision.h"
#include "sherd/shell/offset.h"
#include "sherd/shell/shell.h"
#include "sherd/shell/surface_mesh.h"

namespace sherd {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using Mesh = CGAL::Surface_mesh<Point>;
using Search = CGAL::Orthogonal_k_neighbor_search<CGAL::Search_traits_3<Kernel>>;

Point point_of(const Vec3& p) { return {p.x, p.y, p.z}; }

// The alpha wrap of `points` as an outward triangle mesh.
TriMesh wrap(const std::vector<Point>& points, double alpha, double offset) {
  Mesh w;
  CGAL::alpha_wrap_3(points, alpha, offset, w);
  TriMesh out = from_surface_mesh(w);
  if (signed_volume(out) < 0)
    for (auto& t : out.triangles) std::swap(t[1], t[2]);
  return out;
}

// Distance from p to the nearest of the tree's points.
double nearest(const Search::Tree& tree, const Vec3& p) {
  Search s(tree, point_of(p), 1);
  return std::sqrt(s.begin()->second);
}

}  // namespace

WrappedPointsSurface wrapped_surface_from_points(const std::vector<Vec3>& points, double spacing,
                                                 const WrappedPointsOptions& opt) {
  WrappedPointsSurface out;
  if (points.size() < 4 || !(spacing > 0)) return out;
  std::vector<Point> pts;
  pts.reserve(points.size());
  for (const Vec3& p : points) pts.push_back(point_of(p));
  const Search::Tree tree(pts.begin(), pts.end());
  const auto thickness = [&](const TriMesh& m) {
    const double a = surface_area(m);
    return a > 0 ? signed_volume(m) / a / spacing : 0.0;
  };
  // Coarse to fine: each wrap a solid that keeps most of the coarser one's volume.
  TriMesh kept;
  double kept_volume = 0;
  std::vector<Point> with_fill = pts;
  Vec3 lo = points[0], hi = points[0];
  for (const Vec3& p : points)
    for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], p[k]), hi[k] = std::max(hi[k], p[k]);
  const double first = std::max(opt.first_alpha * norm(hi - lo) / spacing, opt.last_alpha);
  for (double a = first; a >= opt.last_alpha * 0.999; a /= std::sqrt(2.0)) {
    const double alpha = a * spacing, offset = opt.offset * spacing;
    TriMesh w = wrap(with_fill, alpha, offset);
    const auto solid = [&](const TriMesh& m) {
      return thickness(m) >= opt.min_thickness && signed_volume(m) >= opt.keep_volume * kept_volume;
    };
    if (!solid(w) && !kept.triangles.empty() && out.filled == 0) {
      // Fell in through a region the scanner did not see: span it as the coarser wrap does.
      // Once: a finer wrap that falls in again does so between the points themselves.
      std::vector<Point> fill;
      for (const auto& t : kept.triangles) {
        const Vec3 &p = kept.vertices[t[0]], &q = kept.vertices[t[1]], &r = kept.vertices[t[2]];
        if (nearest(tree, (p + q + r) / 3.0) <= opt.fill_beyond * alpha) continue;
        const double edge = std::max({distance(p, q), distance(q, r), distance(r, p)});
        const int n = std::max(1, static_cast<int>(std::ceil(edge / spacing)));
        for (int i = 0; i <= n; ++i)
          for (int j = 0; i + j <= n; ++j) {
            const Vec3 x =
                p + (q - p) * (static_cast<double>(i) / n) + (r - p) * (static_cast<double>(j) / n);
            if (nearest(tree, x) > opt.fill_beyond * alpha) fill.push_back(point_of(x));
          }
      }
      if (fill.empty()) break;
      std::vector<Point> more = with_fill;
      more.insert(more.end(), fill.begin(), fill.end());
      w = wrap(more, alpha, offset);
      if (!solid(w)) break;
      with_fill = std::move(more);
      out.filled += fill.size();
    } else if (!solid(w)) {
      break;
    }
    kept = std::move(w);
    kept_volume = signed_volume(kept);
    out.alpha = a;
    out.thickness = thickness(kept);
  }
  if (kept.triangles.empty()) return out;
  // Rounded off and remeshed, then pulled back onto the points by the wrap's offset.
  const TriMesh smooth = loop_subdivided(kept, opt.subdivisions);
  LevelSetOffsets solid = winding_level_set_offsets(smooth, opt.voxel, {opt.offset * spacing}, 0);
  TriMesh mesh = largest_part(solid.surfaces[0]);
  if (mesh.triangles.empty()) return out;
  // How it lies on the points: each point's distance to it, and its area away from them.
  using Triangle = Kernel::Triangle_3;
  std::vector<Triangle> tris;
  tris.reserve(mesh.triangles.size());
  double area = 0, away = 0;
  for (const auto& t : mesh.triangles) {
    const Vec3 &p = mesh.vertices[t[0]], &q = mesh.vertices[t[1]], &r = mesh.vertices[t[2]];
    tris.emplace_back(point_of(p), point_of(q), point_of(r));
    const double a = 0.5 * norm(cross(q - p, r - p));
    area += a;
    if (nearest(tree, (p + q + r) / 3.0) > 2 * spacing) away += a;
  }
  using Tree = CGAL::AABB_tree<CGAL::AABB_traits<
      Kernel, CGAL::AABB_triangle_primitive<Kernel, std::vector<Triangle>::const_iterator>>>;
  Tree faces(tris.cbegin(), tris.cend());
  faces.accelerate_distance_queries();
  std::vector<double> d;
  d.reserve(pts.size());
  // Each point's distance, and the outward normal where it lies: a single view's points all
  // face one way (its wrap is a slab around them), a whole object's face every way.
  std::vector<Vec3> normals;
  normals.reserve(pts.size());
  Vec3 mean{0, 0, 0};
  for (const Point& p : pts) {
    const auto [c, id] = faces.closest_point_and_primitive(p);
    d.push_back(std::sqrt(CGAL::squared_distance(p, c)) / spacing);
    const Kernel::Vector_3 n = CGAL::normal(id->vertex(0), id->vertex(1), id->vertex(2));
    normals.push_back(normalized(Vec3{n.x(), n.y(), n.z()}));
    mean = mean + normals.back();
  }
  if (norm(mean) > 0) {
    std::size_t facing = 0;
    for (const Vec3& n : normals) facing += dot(n, mean) > 0 ? 1 : 0;
    out.facing = static_cast<double>(facing) / static_cast<double>(normals.size());
  }
  std::sort(d.begin(), d.end());
  out.median_distance = d[d.size() / 2];
  out.p95_distance = d[std::min(d.size() - 1, d.size() * 95 / 100)];
  out.bridged = area > 0 ? away / area : 1;
  if (out.bridged > opt.max_bridged || out.p95_distance > opt.max_p95 ||
      out.facing > opt.max_facing)
    return out;
  out.mesh = std::move(mesh);
  return out;
}

}  // namespace sherd
