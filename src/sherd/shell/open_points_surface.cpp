#include "sherd/shell/open_points_surface.h"

#include <CGAL/Advancing_front_surface_reconstruction.h>
#include <CGAL/Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Random.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <iterator>
#include <utility>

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

// The largest part by area of triangles through the points.
OpenPointsSurface largest(const std::vector<Vec3>& points,
                          std::vector<std::array<std::uint32_t, 3>> triangles, double bound) {
  OpenPointsSurface out;
  out.max_edge = bound;
  TriMesh all;
  all.vertices = points;
  all.triangles = std::move(triangles);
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
  out.area = best;
  out.mesh = canonical(parts[kept]);
  out.boundary = analyze(out.mesh).boundary_edges;
  return out;
}

// The advancing front through the points with edges up to `bound`.
OpenPointsSurface advancing_front(const std::vector<Vec3>& points, double bound) {
  std::vector<Kernel::Point_3> pts;
  pts.reserve(points.size());
  for (const Vec3& p : points) pts.emplace_back(p.x, p.y, p.z);
  std::vector<std::array<std::size_t, 3>> facets;
  // The Delaunay triangulation inserts the points in a spatial sort shuffled by CGAL's default
  // random, seeded from the clock: seeded here, the same points give the same surface.
  CGAL::get_default_random() = CGAL::Random(0);
  CGAL::advancing_front_surface_reconstruction(pts.begin(), pts.end(), std::back_inserter(facets),
                                               EdgeBound{bound});
  std::vector<std::array<std::uint32_t, 3>> tris;
  tris.reserve(facets.size());
  for (const auto& f : facets)
    tris.push_back({static_cast<std::uint32_t>(f[0]), static_cast<std::uint32_t>(f[1]),
                    static_cast<std::uint32_t>(f[2])});
  return largest(points, std::move(tris), bound);
}

// The top eigenvector of a symmetric 3 x 3 matrix (power iteration).
Vec3 top_eigenvector(const std::array<std::array<double, 3>, 3>& a) {
  int start = 0;
  for (int i = 1; i < 3; ++i)
    if (a[i][i] > a[start][start]) start = i;
  std::array<double, 3> v{0, 0, 0};
  v[start] = 1;
  for (int it = 0; it < 100; ++it) {
    std::array<double, 3> w{};
    for (int i = 0; i < 3; ++i)
      for (int k = 0; k < 3; ++k) w[i] += a[i][k] * v[k];
    const double len = std::sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
    if (!(len > 0)) break;
    for (int i = 0; i < 3; ++i) v[i] = w[i] / len;
  }
  return {v[0], v[1], v[2]};
}

// Two guesses at a single view's camera axis: the axis the sheet faces most, either way (the
// top eigenvector of the sum of a n n^T over its triangles: right for a side view of a long
// body), and the points' axis of least spread (right for a rounded face whose sheet, cut at
// its depth steps, faces many ways).
std::array<Vec3, 2> view_axes(const std::vector<Vec3>& points, const TriMesh& sheet) {
  std::array<std::array<double, 3>, 3> a{}, c{};
  for (const auto& t : sheet.triangles) {
    const Vec3 n = cross(sheet.vertices[t[1]] - sheet.vertices[t[0]],
                         sheet.vertices[t[2]] - sheet.vertices[t[0]]);
    const double len = norm(n);
    if (!(len > 0)) continue;
    const std::array<double, 3> e{n.x, n.y, n.z};
    for (int i = 0; i < 3; ++i)
      for (int k = 0; k < 3; ++k) a[i][k] += e[i] * e[k] / len;
  }
  Vec3 mean{0, 0, 0};
  for (const Vec3& p : points) mean = mean + p;
  mean = mean / static_cast<double>(points.size());
  for (const Vec3& p : points) {
    const Vec3 d = p - mean;
    const std::array<double, 3> e{d.x, d.y, d.z};
    for (int i = 0; i < 3; ++i)
      for (int k = 0; k < 3; ++k) c[i][k] += e[i] * e[k];
  }
  // The least spread is the top of trace - C.
  const double trace = c[0][0] + c[1][1] + c[2][2];
  for (int i = 0; i < 3; ++i)
    for (int k = 0; k < 3; ++k) c[i][k] = (i == k ? trace : 0) - c[i][k];
  return {top_eigenvector(a), top_eigenvector(c)};
}

// The points as a height field over the plane across `axis` (a depth map: a single view is
// one, seen along its camera's axis): their Delaunay triangulation in that plane, without the
// triangles with an edge longer than `bound` in space (gaps, depth steps). Never folds.
OpenPointsSurface height_field(const std::vector<Vec3>& points, const Vec3& axis, double bound) {
  using Vb = CGAL::Triangulation_vertex_base_with_info_2<std::uint32_t, Kernel>;
  using Tds = CGAL::Triangulation_data_structure_2<Vb>;
  using Delaunay = CGAL::Delaunay_triangulation_2<Kernel, Tds>;
  const auto [u, w] = disc_frame(axis);
  std::vector<std::pair<Kernel::Point_2, std::uint32_t>> pts;
  pts.reserve(points.size());
  for (std::uint32_t i = 0; i < points.size(); ++i)
    pts.emplace_back(Kernel::Point_2(dot(points[i], u), dot(points[i], w)), i);
  CGAL::get_default_random() = CGAL::Random(0);
  Delaunay dt(pts.begin(), pts.end());
  std::vector<std::array<std::uint32_t, 3>> tris;
  for (auto f = dt.finite_faces_begin(); f != dt.finite_faces_end(); ++f) {
    const std::array<std::uint32_t, 3> t{f->vertex(0)->info(), f->vertex(1)->info(),
                                         f->vertex(2)->info()};
    bool ok = true;
    for (int k = 0; k < 3 && ok; ++k) ok = norm(points[t[k]] - points[t[(k + 1) % 3]]) <= bound;
    if (ok) tris.push_back(t);
  }
  return largest(points, std::move(tris), bound);
}

}  // namespace

OpenPointsSurface open_surface_from_points(const std::vector<Vec3>& points, double spacing,
                                           const OpenPointsOptions& opt) {
  double bound = opt.edge_factor * spacing;
  const double limit = std::max(bound, opt.max_edge);
  if (points.size() < 3 || !(bound > 0)) return {};
  OpenPointsSurface best = advancing_front(points, bound);
  if (best.kept_share >= opt.one_share || bound >= limit || best.mesh.triangles.empty())
    return best;
  // Parts apart at depth steps of a view: longer edges join them, in a height field along the
  // view's axis (the advancing front, allowed long edges, folds across the steps). The try
  // whose largest part holds the most points wins (not the most area: a height field's
  // curtains across depth steps add area, not points).
  const std::array<Vec3, 2> axes = view_axes(points, best.mesh);
  for (;; bound *= opt.edge_growth) {
    bound = std::min(bound, limit);
    for (const Vec3& axis : axes) {
      OpenPointsSurface s = height_field(points, axis, bound);
      if (s.mesh.vertices.size() > best.mesh.vertices.size() * 101 / 100) best = std::move(s);
    }
    if (best.kept_share >= opt.one_share || bound >= limit) return best;
  }
}

}  // namespace sherd
