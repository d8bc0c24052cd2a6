#include "sherd/shell/open_points_surface.h"

#include <CGAL/Advancing_front_surface_reconstruction.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Random.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <iterator>

#include "sherd/mesh/measure.h"
#include "sherd/mesh/topology.h"

namespace sherd {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;

// A facet whose edges are all at most `bound` long, ranked by its smallest Delaunay sphere
// (the advancing front's own priority); longer ones never join: they would bridge a gap.
struct EdgeBound {
  double bound;
  template <typename AdvancingFront, typename CellHandle>
  double operator()(const AdvancingFront& adv, CellHandle& c, const int& index) const {
    const double b2 = bound * bound;
    for (int k = 1; k <= 3; ++k) {
      const auto& p = c->vertex((index + k) % 4)->point();
      const auto& q = c->vertex((index + k % 3 + 1) % 4)->point();
      if (CGAL::squared_distance(p, q) > b2) return adv.infinity();
    }
    return adv.smallest_radius_delaunay_sphere(c, index);
  }
};

// The sheet with its normals away from its centroid on the whole (the side a view bulging
// towards the camera shows), vertices sorted by position and triangles by their corners: the
// advancing front's orientation and order vary from run to run, the surface does not.
TriMesh canonical(const TriMesh& m) {
  Vec3 c{0, 0, 0};
  for (const Vec3& v : m.vertices) c = c + v;
  c = c / static_cast<double>(m.vertices.size());
  double outward = 0;
  for (const auto& t : m.triangles) {
    const Vec3 a = m.vertices[t[0]], b = m.vertices[t[1]], d = m.vertices[t[2]];
    outward += dot(cross(b - a, d - a), (a + b + d) / 3.0 - c);
  }
  std::vector<std::uint32_t> order(m.vertices.size()), rank(m.vertices.size());
  for (std::uint32_t i = 0; i < order.size(); ++i) order[i] = i;
  auto key = [&](std::uint32_t i) {
    return std::array<double, 3>{m.vertices[i].x, m.vertices[i].y, m.vertices[i].z};
  };
  std::sort(order.begin(), order.end(),
            [&](std::uint32_t a, std::uint32_t b) { return key(a) < key(b); });
  TriMesh out;
  for (std::uint32_t i = 0; i < order.size(); ++i) {
    rank[order[i]] = i;
    out.vertices.push_back(m.vertices[order[i]]);
  }
  for (const auto& t : m.triangles) {
    std::array<std::uint32_t, 3> r{rank[t[0]], rank[t[1]], rank[t[2]]};
    if (outward < 0) std::swap(r[1], r[2]);
    std::rotate(r.begin(), std::min_element(r.begin(), r.end()), r.end());
    out.triangles.push_back(r);
  }
  std::sort(out.triangles.begin(), out.triangles.end());
  return out;
}

// The largest part of the advancing front through the points with edges up to `bound`.
OpenPointsSurface mesh_once(const std::vector<Vec3>& points,
                            const std::vector<Kernel::Point_3>& pts, double bound) {
  OpenPointsSurface out;
  out.max_edge = bound;
  std::vector<std::array<std::size_t, 3>> facets;
  // The Delaunay triangulation inserts the points in a spatial sort shuffled by CGAL's default
  // random, seeded from the clock: seeded here, the same points give the same surface.
  CGAL::get_default_random() = CGAL::Random(0);
  CGAL::advancing_front_surface_reconstruction(pts.begin(), pts.end(), std::back_inserter(facets),
                                               EdgeBound{bound});
  TriMesh all;
  all.vertices = points;
  all.triangles.reserve(facets.size());
  for (const auto& f : facets)
    all.triangles.push_back({static_cast<std::uint32_t>(f[0]), static_cast<std::uint32_t>(f[1]),
                             static_cast<std::uint32_t>(f[2])});
  std::vector<TriMesh> parts = split_components(all);
  out.parts = parts.size();
  double total = 0, best = 0;
  std::size_t kept = 0;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    const double a = surface_area(parts[i]);
    total += a;
    if (a > best) best = a, kept = i;
  }
  if (!(best > 0)) return out;
  out.kept_share = best / total;
  out.mesh = canonical(parts[kept]);
  out.boundary = analyze(out.mesh).boundary_edges;
  return out;
}

}  // namespace

OpenPointsSurface open_surface_from_points(const std::vector<Vec3>& points, double spacing,
                                           const OpenPointsOptions& opt) {
  OpenPointsSurface best;
  double bound = opt.edge_factor * spacing;
  const double limit = std::max(bound, opt.max_edge);
  if (points.size() < 3 || !(bound > 0)) return best;
  std::vector<Kernel::Point_3> pts;
  pts.reserve(points.size());
  for (const Vec3& p : points) pts.emplace_back(p.x, p.y, p.z);
  for (;; bound *= opt.edge_growth) {
    bound = std::min(bound, limit);
    OpenPointsSurface s = mesh_once(points, pts, bound);
    if (s.kept_share > best.kept_share + 0.01) best = std::move(s);
    if (best.kept_share >= opt.one_share || bound >= limit) return best;
  }
}

}  // namespace sherd
