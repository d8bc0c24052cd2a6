#include "sherd/shell/wrapped_points_surface.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "point_fixtures.h"
#include "sherd/mesh/measure.h"
#include "sherd/shell/closed_points_surface.h"
#include "sherd/shell/points_surface.h"

namespace sherd {
namespace {

constexpr double kPi = std::numbers::pi;

using testing::euler_characteristic;
using testing::expect_one_closed_part;
using testing::sphere_points;
using testing::torus_points;

// The points of `all` below the plane z = top: a cap above it the scanner never saw.
std::vector<Vec3> below(const std::vector<Vec3>& all, double top) {
  std::vector<Vec3> out;
  std::copy_if(all.begin(), all.end(), std::back_inserter(out),
               [&](const Vec3& p) { return p.z < top; });
  return out;
}

TEST(WrappedPointsSurface, SphereWithAnUnsampledCapClosesNearTheTrueOne) {
  // 1600 points 40 mm round, 0.1 mm noise, the cap above z = 28 (15 % of the area) unseen:
  // the advancing front leaves a hole about 14 spacings wide.
  const std::vector<Vec3> points = below(sphere_points(1900, 40, 0.1), 28);
  const double spacing = point_spacing(points);
  ClosedPointsOptions co;
  co.voxel = 0.5;
  EXPECT_TRUE(closed_surface_from_points(points, spacing, co).mesh.triangles.empty());
  WrappedPointsOptions opt;
  opt.voxel = 0.5;
  const WrappedPointsSurface s = wrapped_surface_from_points(points, spacing, opt);
  ASSERT_FALSE(s.mesh.triangles.empty());
  expect_one_closed_part(s.mesh);
  EXPECT_EQ(euler_characteristic(s.mesh), 2);
  // On the points: the sampled part lies on the sphere, the cap spanned below the true one.
  EXPECT_LT(s.median_distance, 0.3);
  EXPECT_LT(s.p95_distance, 1.0);
  double worst = 0;
  for (const Vec3& v : s.mesh.vertices)
    if (v.z < 24) worst = std::max(worst, std::abs(norm(v) - 40));
  EXPECT_LT(worst, 1.0);  // mm: 2.5 % of the radius
  const double cap = kPi * 12 * 12 * (3 * 40 - 12) / 3;
  const double sphere = 4.0 / 3.0 * kPi * 40 * 40 * 40;
  EXPECT_GT(signed_volume(s.mesh), 0.97 * (sphere - cap));
  EXPECT_LT(signed_volume(s.mesh), 1.01 * sphere);
}

TEST(WrappedPointsSurface, TorusWithAnUnsampledCapKeepsItsHole) {
  // The top of the tube (z > 10 of its radius 12: 19 % of the area) unseen all round.
  const std::vector<Vec3> points = below(torus_points(2000, 30, 12), 10);
  WrappedPointsOptions opt;
  opt.voxel = 0.5;
  const WrappedPointsSurface s = wrapped_surface_from_points(points, point_spacing(points), opt);
  ASSERT_FALSE(s.mesh.triangles.empty());
  expect_one_closed_part(s.mesh);
  EXPECT_EQ(euler_characteristic(s.mesh), 0);  // genus 1: the hole stays open
  EXPECT_LT(s.median_distance, 0.3);
  EXPECT_LT(s.p95_distance, 1.0);
  EXPECT_GT(signed_volume(s.mesh), 0.85 * 2 * kPi * kPi * 30 * 12 * 12);
}

TEST(WrappedPointsSurface, OneSideOfASphereIsRefused) {
  // A single view: the half of a sphere facing +z. Its envelope is a slab, not the object.
  std::vector<Vec3> half;
  for (const Vec3& p : sphere_points(1600, 40, 0.1))
    if (p.z > 0) half.push_back(p);
  WrappedPointsOptions opt;
  opt.voxel = 0.5;
  EXPECT_TRUE(wrapped_surface_from_points(half, point_spacing(half), opt).mesh.triangles.empty());
}

}  // namespace
}  // namespace sherd
