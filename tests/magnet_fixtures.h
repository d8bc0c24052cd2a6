#pragma once

#include <cmath>
#include <numbers>
#include <vector>

#include "sherd/base/vec3.h"
#include "sherd/mesh/mesh.h"

namespace sherd::testing {

//! UV sphere of radius r about O, `rings` latitude bands; outward unless inward.
inline void add_sphere(TriMesh& m, double r, int rings, bool inward) {
  const int seg = 2 * rings;
  const auto base = static_cast<std::uint32_t>(m.vertices.size());
  m.vertices.push_back({0, 0, r});
  for (int i = 1; i < rings; ++i)
    for (int j = 0; j < seg; ++j) {
      const double th = std::numbers::pi * i / rings, ph = 2 * std::numbers::pi * j / seg;
      m.vertices.push_back(
          {r * std::sin(th) * std::cos(ph), r * std::sin(th) * std::sin(ph), r * std::cos(th)});
    }
  m.vertices.push_back({0, 0, -r});
  const auto south = static_cast<std::uint32_t>(m.vertices.size() - 1);
  auto at = [&](int i, int j) {
    return base + 1 + static_cast<std::uint32_t>((i - 1) * seg + (j % seg));
  };
  auto tri = [&](std::uint32_t a, std::uint32_t b, std::uint32_t c) {
    if (inward)
      m.triangles.push_back({a, c, b});
    else
      m.triangles.push_back({a, b, c});
  };
  for (int j = 0; j < seg; ++j) tri(base, at(1, j), at(1, j + 1));
  for (int i = 1; i + 1 < rings; ++i)
    for (int j = 0; j < seg; ++j) {
      tri(at(i, j), at(i + 1, j), at(i + 1, j + 1));
      tri(at(i, j), at(i + 1, j + 1), at(i, j + 1));
    }
  for (int j = 0; j < seg; ++j) tri(at(rings - 1, j), south, at(rings - 1, j + 1));
}

//! The shell between spheres r_in and r_out (a closed solid with a cavity).
inline TriMesh sphere_shell(double r_in, double r_out, int rings = 90) {
  TriMesh m;
  add_sphere(m, r_out, rings, false);
  add_sphere(m, r_in, rings, true);
  return m;
}

inline TriMesh sphere(double r, int rings = 90) {
  TriMesh m;
  add_sphere(m, r, rings, false);
  return m;
}

//! Axis-aligned cube of half-size h about O, each face split into n x n quads; outward unless
//! inward. Seen from O its faces are tilted up to ~55 degrees from the radial lines.
inline void add_cube(TriMesh& m, double h, int n, bool inward) {
  for (int axis = 0; axis < 3; ++axis)
    for (int sign : {-1, 1}) {
      const auto base = static_cast<std::uint32_t>(m.vertices.size());
      const int i = (axis + 1) % 3, j = (axis + 2) % 3;
      for (int a = 0; a <= n; ++a)
        for (int b = 0; b <= n; ++b) {
          double v[3];
          v[axis] = sign * h, v[i] = -h + 2 * h * a / n, v[j] = -h + 2 * h * b / n;
          m.vertices.push_back({v[0], v[1], v[2]});
        }
      auto at = [&](int a, int b) { return base + static_cast<std::uint32_t>(a * (n + 1) + b); };
      // (i, j, axis) is right-handed: counter-clockwise in (i, j) faces +axis.
      const bool flip = (sign < 0) != inward;
      auto tri = [&](std::uint32_t x, std::uint32_t y, std::uint32_t z) {
        if (flip)
          m.triangles.push_back({x, z, y});
        else
          m.triangles.push_back({x, y, z});
      };
      for (int a = 0; a < n; ++a)
        for (int b = 0; b < n; ++b) {
          tri(at(a, b), at(a + 1, b), at(a + 1, b + 1));
          tri(at(a, b), at(a + 1, b + 1), at(a, b + 1));
        }
    }
}

//! The shell between cubes of half-size h_in and h_out: flat faces, slanted to the radial lines.
inline TriMesh cube_shell(double h_in, double h_out, int n = 4) {
  TriMesh m;
  add_cube(m, h_out, n, false);
  add_cube(m, h_in, n, true);
  return m;
}

inline TriMesh cube(double h, int n = 4) {
  TriMesh m;
  add_cube(m, h, n, false);
  return m;
}

//! A ragged fragment around unit vector c: a zigzag polygon of mean angular radius rad.
inline std::vector<Vec3> ragged_fragment(Vec3 c, double rad, int n = 40, double ragged = 0.15) {
  c = normalized(c);
  const Vec3 u = normalized(cross(c, std::abs(c.z) < 0.9 ? Vec3{0, 0, 1} : Vec3{1, 0, 0}));
  const Vec3 w = cross(c, u);
  std::vector<Vec3> out;
  for (int i = 0; i < n; ++i) {
    const double a = 2 * std::numbers::pi * i / n;
    const double r = rad * (1 + ragged * ((i % 2) ? 1 : -1) + 0.1 * std::sin(3 * a));
    out.push_back(normalized(std::cos(r) * c + std::sin(r) * (std::cos(a) * u + std::sin(a) * w)));
  }
  return out;  // counter-clockwise seen from outside: u, w, c right-handed
}

}  // namespace sherd::testing
