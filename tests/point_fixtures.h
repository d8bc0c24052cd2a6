#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "sherd/base/vec3.h"
#include "sherd/mesh/mesh.h"
#include "sherd/mesh/topology.h"

namespace sherd::testing {

//! Points uniform by area on a torus about the z axis (tube radius r about a circle of radius
//! `big`): a point's angle around the tube is kept with probability (big + r cos v) / (big + r).
inline std::vector<Vec3> torus_points(std::size_t n, double big, double r, unsigned seed = 2) {
  constexpr double kPi = std::numbers::pi;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<Vec3> out;
  while (out.size() < n) {
    const double a = 2 * kPi * u(rng), v = 2 * kPi * u(rng);
    if (u(rng) > (big + r * std::cos(v)) / (big + r)) continue;
    const double w = big + r * std::cos(v);
    out.push_back({w * std::cos(a), w * std::sin(a), r * std::sin(v)});
  }
  return out;
}

//! Points uniform by area on a sphere of radius r about the origin, with Gaussian noise.
inline std::vector<Vec3> sphere_points(std::size_t n, double r, double noise = 0,
                                       unsigned seed = 1) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g;
  std::vector<Vec3> out;
  while (out.size() < n) {
    Vec3 d{g(rng), g(rng), g(rng)};
    if (norm(d) < 1e-9) continue;
    out.push_back(d * (r / norm(d)) + Vec3{g(rng), g(rng), g(rng)} * noise);
  }
  return out;
}

//! V - E + F of a closed triangle mesh: 2 - 2 genus per part.
inline long euler_characteristic(const TriMesh& m) {
  return static_cast<long>(m.vertices.size()) - static_cast<long>(m.triangles.size()) / 2;
}

//! m is one closed, consistently oriented part enclosing a positive volume.
inline void expect_one_closed_part(const TriMesh& m) {
  const TopologyReport r = analyze(m);
  EXPECT_TRUE(r.closed()) << r.summary();
  EXPECT_TRUE(r.consistently_oriented) << r.summary();
  EXPECT_EQ(r.components, 1u) << r.summary();
  EXPECT_GT(r.volume, 0);
}

}  // namespace sherd::testing
