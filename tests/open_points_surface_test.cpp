#include "sherd/shell/open_points_surface.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <set>

#include "sherd/mesh/measure.h"
#include "sherd/mesh/topology.h"
#include "sherd/shell/points_surface.h"

namespace sherd {
namespace {

constexpr double kPi = std::numbers::pi;

// A bumpy terrain, as a depth camera above it sees it.
double bump(double x, double y) { return 4 * std::sin(x / 9) * std::cos(y / 11); }

// One point a cell of a `step` grid over [0, size]², jittered by a fifth of a step, skipping
// the band gap_lo < x < gap_hi: a range image of the terrain.
std::vector<Vec3> terrain_points(double size, double step, double gap_lo = 0, double gap_hi = 0) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> j(-0.2 * step, 0.2 * step);
  std::vector<Vec3> out;
  for (double x = 0; x <= size + 1e-9; x += step)
    for (double y = 0; y <= size + 1e-9; y += step) {
      const double px = std::clamp(x + j(rng), 0.0, size), py = std::clamp(y + j(rng), 0.0, size);
      if (px > gap_lo && px < gap_hi) continue;
      out.push_back({px, py, bump(px, py)});
    }
  return out;
}

// The terrain's area over [x0, x1] x [0, size] (midpoint rule on a fine grid).
double terrain_area(double x0, double x1, double size) {
  const int n = 400;
  const double hx = (x1 - x0) / n, hy = size / n, e = 1e-4;
  double a = 0;
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < n; ++k) {
      const double x = x0 + (i + 0.5) * hx, y = (k + 0.5) * hy;
      const double fx = (bump(x + e, y) - bump(x - e, y)) / (2 * e);
      const double fy = (bump(x, y + e) - bump(x, y - e)) / (2 * e);
      a += std::sqrt(1 + fx * fx + fy * fy) * hx * hy;
    }
  return a;
}

double longest_edge(const TriMesh& m) {
  double d = 0;
  for (const auto& t : m.triangles)
    for (int k = 0; k < 3; ++k)
      d = std::max(d, norm(m.vertices[t[k]] - m.vertices[t[(k + 1) % 3]]));
  return d;
}

// The upper half of a sphere of radius r, uniform by area (a Fibonacci lattice), with noise
// of `noise`: what a camera above it sees.
std::vector<Vec3> dome_points(std::size_t n, double r, double noise) {
  std::mt19937 rng(5);
  std::normal_distribution<double> g(0, noise);
  std::vector<Vec3> out;
  const double golden = kPi * (3 - std::sqrt(5.0));
  for (std::size_t i = 0; i < n; ++i) {
    const double z = (static_cast<double>(i) + 0.5) / static_cast<double>(n);  // area-uniform
    const double w = std::sqrt(1 - z * z), a = golden * static_cast<double>(i);
    out.push_back(Vec3{w * std::cos(a), w * std::sin(a), z} * (r + g(rng)));
  }
  return out;
}

TEST(OpenPointsSurface, TerrainSeenFromAboveIsOneOpenSheetOfItsArea) {
  const std::vector<Vec3> points = terrain_points(100, 2);
  const double spacing = point_spacing(points);
  // The balls close nothing around a sheet: no closed surface, the verdict this is for.
  PointsSurfaceOptions closed;
  closed.voxel = 0.5;
  closed.max_radius = 10;
  ASSERT_EQ(surface_from_points(points, closed).failure, PointsFailure::OpenGap);

  const OpenPointsSurface s = open_surface_from_points(points, spacing);
  const TopologyReport r = analyze(s.mesh);
  EXPECT_EQ(r.components, 1u);
  EXPECT_GT(r.boundary_edges, 0u);
  EXPECT_EQ(r.non_manifold_edges, 0u);
  EXPECT_TRUE(r.consistently_oriented);
  EXPECT_GT(s.kept_share, 0.99);
  // Its vertices are the points; no edge is longer than 4 spacings.
  const std::set<std::array<double, 3>> given = [&] {
    std::set<std::array<double, 3>> g;
    for (const Vec3& p : points) g.insert({p.x, p.y, p.z});
    return g;
  }();
  for (const Vec3& v : s.mesh.vertices) EXPECT_TRUE(given.count({v.x, v.y, v.z}));
  EXPECT_GE(s.mesh.vertices.size(), points.size() * 99 / 100);
  EXPECT_LE(longest_edge(s.mesh), 4 * spacing + 1e-9);
  EXPECT_NEAR(surface_area(s.mesh) / terrain_area(0, 100, 100), 1, 0.02);
}

TEST(OpenPointsSurface, DomeSeenFromAboveKeepsToTheSphere) {
  const double r = 40;
  const std::vector<Vec3> points = dome_points(4000, r, 0.05);
  const OpenPointsSurface s = open_surface_from_points(points, point_spacing(points));
  const TopologyReport rep = analyze(s.mesh);
  EXPECT_EQ(rep.components, 1u);
  EXPECT_GT(rep.boundary_edges, 0u);
  // No triangle cuts across the dome: every centroid lies within 2 % of the sphere.
  for (const auto& t : s.mesh.triangles) {
    const Vec3 c = (s.mesh.vertices[t[0]] + s.mesh.vertices[t[1]] + s.mesh.vertices[t[2]]) / 3.0;
    ASSERT_NEAR(norm(c), r, 0.02 * r);
  }
  EXPECT_NEAR(surface_area(s.mesh) / (2 * kPi * r * r), 1, 0.05);
  // Oriented outward, away from the sphere's centre (the side the camera saw).
  double outward = 0;
  for (const auto& t : s.mesh.triangles) {
    const Vec3 a = s.mesh.vertices[t[0]], b = s.mesh.vertices[t[1]], c = s.mesh.vertices[t[2]];
    outward += dot(cross(b - a, c - a), a + b + c);
  }
  EXPECT_GT(outward, 0);
}

TEST(OpenPointsSurface, AGapWiderThanTheEdgeBoundStaysOpen) {
  // A band 10 mm wide with no points (five spacings): the two sides stay apart and the larger
  // (60 % of the area) is kept.
  const std::vector<Vec3> points = terrain_points(100, 2, 61, 71);
  const OpenPointsSurface s = open_surface_from_points(points, point_spacing(points));
  EXPECT_EQ(s.parts, 2u);
  EXPECT_EQ(analyze(s.mesh).components, 1u);
  for (const Vec3& v : s.mesh.vertices) ASSERT_LT(v.x, 61);
  const double left = terrain_area(0, 61, 100), right = terrain_area(71, 100, 100);
  EXPECT_NEAR(s.kept_share, left / (left + right), 0.03);
}

TEST(OpenPointsSurface, GrowsTheEdgeBoundUpToMaxEdgeToBridgeANarrowGap) {
  // The same band, with edges allowed up to 14 mm: one sheet across it.
  const std::vector<Vec3> points = terrain_points(100, 2, 61, 71);
  OpenPointsOptions opt;
  opt.max_edge = 14;
  const OpenPointsSurface s = open_surface_from_points(points, point_spacing(points), opt);
  EXPECT_GT(s.kept_share, 0.99);
  EXPECT_GT(s.max_edge, 10);
  EXPECT_LE(longest_edge(s.mesh), 14 + 1e-9);
}

TEST(OpenPointsSurface, ADepthStepOfAViewIsJoinedWithoutFolds) {
  // A terrace 12 mm above the rest (six spacings: a depth step, with no points on its wall,
  // as a camera above sees it). Edges up to 20 mm join the two sides into one sheet that
  // faces the camera everywhere: no triangle turned over (a fold).
  std::vector<Vec3> points = terrain_points(100, 2);
  for (Vec3& p : points)
    if (p.x > 50) p.z += 12;
  OpenPointsOptions opt;
  opt.max_edge = 20;
  const OpenPointsSurface s = open_surface_from_points(points, point_spacing(points), opt);
  EXPECT_GT(s.kept_share, 0.99);
  const TopologyReport r = analyze(s.mesh);
  EXPECT_EQ(r.components, 1u);
  EXPECT_TRUE(r.consistently_oriented);
  EXPECT_GE(s.mesh.vertices.size(), points.size() * 99 / 100);
  // Up to sign: count the triangles that face against the rest by more than a wall's tilt
  // (the wall's slivers stand on edge).
  std::size_t up = 0, down = 0;
  for (const auto& t : s.mesh.triangles) {
    const Vec3 n = cross(s.mesh.vertices[t[1]] - s.mesh.vertices[t[0]],
                         s.mesh.vertices[t[2]] - s.mesh.vertices[t[0]]);
    const double nz = n.z / norm(n);
    if (nz > 0.1) ++up;
    if (nz < -0.1) ++down;
  }
  EXPECT_EQ(std::min(up, down), 0u) << up << " triangles face up, " << down << " down";
}

TEST(OpenPointsSurface, SamePointsGiveTheSameSheet) {
  const std::vector<Vec3> points = dome_points(3000, 30, 0.1);
  const double spacing = point_spacing(points);
  const OpenPointsSurface a = open_surface_from_points(points, spacing);
  const OpenPointsSurface b = open_surface_from_points(points, spacing);
  ASSERT_EQ(a.mesh.triangles, b.mesh.triangles);
  ASSERT_EQ(a.mesh.vertices.size(), b.mesh.vertices.size());
  for (std::size_t i = 0; i < a.mesh.vertices.size(); ++i)
    ASSERT_EQ(norm(a.mesh.vertices[i] - b.mesh.vertices[i]), 0);
}

}  // namespace
}  // namespace sherd
