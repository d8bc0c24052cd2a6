#include "sherd/puzzle/sector.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "sherd/base/errors.h"
#include "sherd/puzzle/cap_triangulation.h"

namespace sherd {
namespace {

std::vector<Vec3> checked_outline(const std::vector<Vec3>& outline) {
  if (outline.size() < 3)
    throw GeometryError(
        fmt::format("sector outline: {} vertices; a fragment needs at least 3", outline.size()));
  std::vector<Vec3> p;
  p.reserve(outline.size());
  for (const Vec3& v : outline) {
    if (!(norm(v) > 0.5 && norm(v) < 2))
      throw GeometryError(
          "sector outline: a vertex is not a unit vector (or is NaN); outlines live on the unit "
          "sphere");
    p.push_back(normalized(v));
  }
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec3& a = p[i];
    const Vec3& b = p[(i + 1) % p.size()];
    if (norm(cross(a, b)) < 1e-12)
      throw GeometryError(
          fmt::format("sector outline: edge {} joins {} points; split edges of half a circle or "
                      "more, and remove "
                      "duplicate vertices",
                      i, dot(a, b) > 0 ? "two coincident" : "two antipodal"));
  }
  return p;
}

//! Closest distance from the origin to the triangle a, b, c (Ericson, Real-Time
//! Collision Detection, 5.1.5, with the query point at the origin).
double origin_distance(const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 ab = b - a, ac = c - a, ap = -a;
  const double d1 = dot(ab, ap), d2 = dot(ac, ap);
  if (d1 <= 0 && d2 <= 0) return norm(a);
  const Vec3 bp = -b;
  const double d3 = dot(ab, bp), d4 = dot(ac, bp);
  if (d3 >= 0 && d4 <= d3) return norm(b);
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return norm(a + ab * (d1 / (d1 - d3)));
  const Vec3 cp = -c;
  const double d5 = dot(ab, cp), d6 = dot(ac, cp);
  if (d6 >= 0 && d5 <= d6) return norm(c);
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return norm(a + ac * (d2 / (d2 - d6)));
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0)
    return norm(b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6))));
  const double denom = 1 / (va + vb + vc);
  return norm(a + ab * (vb * denom) + ac * (vc * denom));
}

}  // namespace

SectorGeometry sector_geometry(const std::vector<Vec3>& outline, const SectorOptions& opt) {
  if (!(opt.r_near > 0))
    throw ConfigError(fmt::format("sector: r_near = {} must be positive", opt.r_near));
  if (opt.r_far != 0 && !(opt.r_far > opt.r_near))
    throw ConfigError(
        fmt::format("sector: r_far = {} must exceed r_near = {} (or be 0 to set later)", opt.r_far,
                    opt.r_near));
  if (!(opt.max_cap_edge_deg > 0.1))
    throw ConfigError(
        fmt::format("sector: max_cap_edge_deg = {} must be above 0.1", opt.max_cap_edge_deg));
  const std::vector<Vec3> p = checked_outline(outline);
  CapTriangulation cap = triangulate_spherical_polygon(p);
  refine_cap(cap, static_cast<int>(p.size()), opt.max_cap_edge_deg * std::numbers::pi / 180);
  SectorGeometry g;
  g.cap_directions = std::move(cap.directions);
  g.cap_triangles = std::move(cap.triangles);
  g.outline_size = static_cast<int>(p.size());
  g.r_near = opt.r_near;
  g.r_far = opt.r_far;
  return g;
}

double min_cap_plane_distance(const SectorGeometry& g) {
  double best = 1;
  for (const auto& t : g.cap_triangles)
    best = std::min(best, origin_distance(g.cap_directions[t[0]], g.cap_directions[t[1]],
                                          g.cap_directions[t[2]]));
  return best;
}

double far_radius_for(const SectorGeometry& g, double artefact_radius) {
  const double d = min_cap_plane_distance(g);
  if (!(d > 1e-9)) throw GeometryError("sector: a far-cap triangle passes through the centre O");
  return artefact_radius / d * 1.01;
}

TriMesh sector_mesh(const SectorGeometry& g) {
  if (!(g.r_far > g.r_near && g.r_near > 0))
    throw ConfigError(fmt::format("sector: need 0 < r_near < r_far, got r_near = {}, r_far = {}",
                                  g.r_near, g.r_far));
  TriMesh mesh;
  const auto n = static_cast<std::uint32_t>(g.cap_directions.size());
  for (const Vec3& d : g.cap_directions) mesh.vertices.push_back(d * g.r_near);
  for (const Vec3& d : g.cap_directions) mesh.vertices.push_back(d * g.r_far);
  for (const auto& t : g.cap_triangles) {
    const auto a = static_cast<std::uint32_t>(t[0]), b = static_cast<std::uint32_t>(t[1]),
               c = static_cast<std::uint32_t>(t[2]);
    mesh.triangles.push_back({a, c, b});
    mesh.triangles.push_back({n + a, n + b, n + c});
  }
  const auto m = static_cast<std::uint32_t>(g.outline_size);
  for (std::uint32_t i = 0; i < m; ++i) {
    const std::uint32_t j = (i + 1) % m;
    mesh.triangles.push_back({i, n + j, n + i});
    mesh.triangles.push_back({i, j, n + j});
  }
  return mesh;
}

double sector_mesh_volume(const SectorGeometry& g) {
  double sum = 0;
  for (const auto& t : g.cap_triangles)
    sum += orient(g.cap_directions[t[0]], g.cap_directions[t[1]], g.cap_directions[t[2]]);
  return sum / 6 * (std::pow(g.r_far, 3) - std::pow(g.r_near, 3));
}

std::vector<std::array<Vec3, 8>> kerf_slabs(const std::vector<Vec3>& outline, double r_near,
                                            double r_far, double kerf) {
  const std::vector<Vec3> p = checked_outline(outline);
  const double h = kerf / 2, r0 = 0.5 * r_near, r1 = 1.05 * r_far;
  std::vector<std::array<Vec3, 8>> slabs;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec3& a = p[i];
    const Vec3& b = p[(i + 1) % p.size()];
    const Vec3 n = normalized(cross(a, b));
    std::array<Vec3, 8> s;
    for (int k = 0; k < 8; ++k) {
      const double r = (k & 1) ? r1 : r0;
      const Vec3& e = (k & 2) ? b : a;
      s[k] = e * r + n * ((k & 4) ? h : -h);
    }
    slabs.push_back(s);
  }
  return slabs;
}

std::vector<std::vector<Vec3>> kerf_posts(const std::vector<Vec3>& outline, double r_near,
                                          double r_far, double kerf, int sides) {
  const std::vector<Vec3> p = checked_outline(outline);
  const double r0 = 0.5 * r_near, r1 = 1.05 * r_far;
  // Circumscribed, so the polygonal post contains the round one.
  const double rho = kerf / 2 / std::cos(std::numbers::pi / sides);
  std::vector<std::vector<Vec3>> posts;
  const std::size_t m = p.size();
  for (std::size_t i = 0; i < m; ++i) {
    const Vec3& axis = p[i];
    if (orient(p[(i + m - 1) % m], axis, p[(i + 1) % m]) >= 0)
      continue;  // convex: the slabs cover it
    const auto [u, w] = disc_frame(axis);
    std::vector<Vec3> post;
    for (int ring = 0; ring < 2; ++ring)
      for (int j = 0; j < sides; ++j) {
        const double t = 2 * std::numbers::pi * j / sides;
        post.push_back(axis * (ring ? r1 : r0) + (u * std::cos(t) + w * std::sin(t)) * rho);
      }
    posts.push_back(std::move(post));
  }
  return posts;
}

TriMesh slab_mesh(const std::array<Vec3, 8>& slab) {
  TriMesh mesh;
  mesh.vertices.assign(slab.begin(), slab.end());
  // Unit-cube faces, counter-clockwise seen from outside, as quads.
  const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                           {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& q : quads) {
    mesh.triangles.push_back({std::uint32_t(q[0]), std::uint32_t(q[1]), std::uint32_t(q[2])});
    mesh.triangles.push_back({std::uint32_t(q[0]), std::uint32_t(q[2]), std::uint32_t(q[3])});
  }
  return mesh;
}

}  // namespace sherd
