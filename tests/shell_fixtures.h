#pragma once
// Test solids for the shell stage: a UV sphere, a prism over a star-shaped
// outline (a box with a thin fin) and the outer wall of the bundled urn.

#include <cmath>
#include <cstdint>
#include <numbers>
#include <utility>
#include <vector>

#include "sherd/mesh/mesh.h"
#include "sherd/mesh/urn.h"

namespace sherd::testing {

//! A closed, outward UV sphere.
inline TriMesh uv_sphere(double radius, int rings, int segments, Vec3 centre = {}) {
  TriMesh m;
  m.vertices.push_back(centre + Vec3{0, 0, -radius});
  for (int i = 1; i < rings; ++i) {
    double phi = std::numbers::pi * i / rings - std::numbers::pi / 2;
    for (int j = 0; j < segments; ++j) {
      double th = 2 * std::numbers::pi * j / segments;
      m.vertices.push_back(centre + Vec3{radius * std::cos(phi) * std::cos(th),
                                         radius * std::cos(phi) * std::sin(th),
                                         radius * std::sin(phi)});
    }
  }
  m.vertices.push_back(centre + Vec3{0, 0, radius});
  auto v = [&](int i, int j) {
    return static_cast<std::uint32_t>(1 + (i - 1) * segments + (j % segments));
  };
  auto top = static_cast<std::uint32_t>(m.vertices.size() - 1);
  for (int j = 0; j < segments; ++j) {
    m.triangles.push_back({0, v(1, j + 1), v(1, j)});
    m.triangles.push_back({top, v(rings - 1, j), v(rings - 1, j + 1)});
    for (int i = 1; i + 1 < rings; ++i) {
      m.triangles.push_back({v(i, j), v(i, j + 1), v(i + 1, j + 1)});
      m.triangles.push_back({v(i, j), v(i + 1, j + 1), v(i + 1, j)});
    }
  }
  return m;
}

//! A closed prism from z0 to z1 over a CCW outline that is star-shaped from `star`.
inline TriMesh star_prism(const std::vector<std::pair<double, double>>& outline,
                          std::pair<double, double> star, double z0, double z1) {
  TriMesh m;
  auto n = static_cast<std::uint32_t>(outline.size());
  for (auto [x, y] : outline) m.vertices.push_back({x, y, z0});
  for (auto [x, y] : outline) m.vertices.push_back({x, y, z1});
  m.vertices.push_back({star.first, star.second, z0});
  m.vertices.push_back({star.first, star.second, z1});
  std::uint32_t cb = 2 * n, ct = 2 * n + 1;
  for (std::uint32_t i = 0; i < n; ++i) {
    std::uint32_t j = (i + 1) % n;
    m.triangles.push_back({cb, j, i});
    m.triangles.push_back({ct, n + i, n + j});
    m.triangles.push_back({i, j, n + j});
    m.triangles.push_back({i, n + j, n + i});
  }
  return m;
}

//! A 60 mm cube (0..60) with a fin 30 mm long and `fin` mm thick on its +x side, 60 mm tall.
inline TriMesh box_with_fin(double fin) {
  double lo = 30 - fin / 2, hi = 30 + fin / 2;
  return star_prism({{0, 0}, {60, 0}, {60, lo}, {90, lo}, {90, hi}, {60, hi}, {60, 60}, {0, 60}},
                    {30, 30}, 0, 60);
}

//! The urn's outer wall as a scan sees it: a surface of revolution closed at
//! the foot by a disc and open at the rim (the mouth), z from 0 to the rim.
inline TriMesh urn_outer_surface(const UrnProfile& p, int segments, int subdivide) {
  std::vector<std::pair<double, double>> rz;
  for (std::size_t i = 0; i + 1 < p.outer.size(); ++i)
    for (int s = 0; s < subdivide; ++s) {
      double f = static_cast<double>(s) / subdivide;
      rz.push_back({p.outer[i].first * (1 - f) + p.outer[i + 1].first * f,
                    p.outer[i].second * (1 - f) + p.outer[i + 1].second * f});
    }
  rz.push_back(p.outer.back());
  TriMesh m;
  m.vertices.push_back({0, 0, rz[0].second});
  for (auto [r, z] : rz)
    for (int j = 0; j < segments; ++j) {
      double th = 2 * std::numbers::pi * j / segments;
      m.vertices.push_back({r * std::cos(th), r * std::sin(th), z});
    }
  auto v = [&](std::size_t i, int j) {
    return static_cast<std::uint32_t>(1 + i * segments + (j % segments));
  };
  for (int j = 0; j < segments; ++j) {
    m.triangles.push_back({0, v(0, j + 1), v(0, j)});
    for (std::size_t i = 0; i + 1 < rz.size(); ++i) {
      m.triangles.push_back({v(i, j), v(i, j + 1), v(i + 1, j + 1)});
      m.triangles.push_back({v(i, j), v(i + 1, j + 1), v(i + 1, j)});
    }
  }
  return m;
}

//! Directions spread evenly over the sphere (Fibonacci lattice).
inline std::vector<Vec3> sphere_directions(int n) {
  std::vector<Vec3> d;
  double golden = std::numbers::pi * (3 - std::sqrt(5.0));
  for (int i = 0; i < n; ++i) {
    double z = 1 - 2 * (i + 0.5) / n, r = std::sqrt(1 - z * z);
    d.push_back({r * std::cos(golden * i), r * std::sin(golden * i), z});
  }
  return d;
}

}  // namespace sherd::testing
