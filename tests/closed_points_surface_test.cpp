#include "sherd/shell/closed_points_surface.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "point_fixtures.h"
#include "sherd/mesh/measure.h"
#include "sherd/mesh/topology.h"
#include "sherd/shell/points_surface.h"

namespace sherd {
namespace {

constexpr double kPi = std::numbers::pi;

using testing::euler_characteristic;
using testing::expect_one_closed_part;
using testing::sphere_points;
using testing::torus_points;

TEST(ClosedPointsSurface, SparseNoisySphereClosesOnTheTrueOne) {
  // 1500 points 40 mm round lie about 3.6 mm apart: too sparse for balls that keep the shape.
  const std::vector<Vec3> points = sphere_points(1500, 40, 0.1);
  ClosedPointsOptions opt;
  opt.voxel = 0.5;
  const ClosedPointsSurface s = closed_surface_from_points(points, point_spacing(points), opt);
  ASSERT_FALSE(s.mesh.triangles.empty());
  expect_one_closed_part(s.mesh);
  EXPECT_GT(s.point_share, 0.99);
  EXPECT_NEAR(signed_volume(s.mesh) / (4.0 / 3.0 * kPi * 40 * 40 * 40), 1.0, 0.04);
  // Smooth: every vertex within 1 mm of the sphere (a flat facet's middle lies 0.3 mm in).
  double worst = 0;
  for (const Vec3& v : s.mesh.vertices) worst = std::max(worst, std::abs(norm(v) - 40));
  EXPECT_LT(worst, 1.0);
}

TEST(ClosedPointsSurface, SparseTorusKeepsItsHole) {
  const std::vector<Vec3> points = torus_points(1500, 30, 12);
  ClosedPointsOptions opt;
  opt.voxel = 0.5;
  const ClosedPointsSurface s = closed_surface_from_points(points, point_spacing(points), opt);
  ASSERT_FALSE(s.mesh.triangles.empty());
  expect_one_closed_part(s.mesh);
  EXPECT_EQ(euler_characteristic(s.mesh), 0);  // genus 1: the hole stays open
  EXPECT_NEAR(signed_volume(s.mesh) / (2 * kPi * kPi * 30 * 12 * 12), 1.0, 0.06);
}

TEST(ClosedPointsSurface, OneSideOfAnObjectDoesNotClose) {
  // A hemisphere (the side a single view sees) leaves a hole as wide as the object.
  std::vector<Vec3> points;
  for (const Vec3& p : sphere_points(3000, 40))
    if (p.z > 0) points.push_back(p);
  const ClosedPointsSurface s = closed_surface_from_points(points, point_spacing(points));
  EXPECT_TRUE(s.mesh.triangles.empty());
  EXPECT_GT(s.widest_hole, 40);
}

TEST(ClosedPointsSurface, TooFewPointsForTheShapeDoNotClose) {
  // 120 points on a torus whose tube is thin for them (points 9 mm apart on a 4 mm tube).
  const std::vector<Vec3> points = torus_points(120, 30, 4);
  const ClosedPointsSurface s = closed_surface_from_points(points, point_spacing(points));
  EXPECT_TRUE(s.mesh.triangles.empty());
}

}  // namespace
}  // namespace sherd
