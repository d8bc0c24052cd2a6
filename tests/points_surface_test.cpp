#include "sherd/shell/points_surface.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "point_fixtures.h"
#include "sherd/mesh/measure.h"
#include "sherd/mesh/topology.h"

namespace sherd {
namespace {

constexpr double kPi = std::numbers::pi;

// Points uniform by area on a sphere of radius r about c.
std::vector<Vec3> sphere_points(std::size_t n, double r, Vec3 c = {}, unsigned seed = 1) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g;
  std::vector<Vec3> out;
  while (out.size() < n) {
    Vec3 d{g(rng), g(rng), g(rng)};
    if (norm(d) < 1e-9) continue;
    out.push_back(c + d * (r / norm(d)));
  }
  return out;
}

using testing::euler_characteristic;
using testing::expect_one_closed_part;
using testing::torus_points;

TEST(PointSpacing, IsTheGridStepOfAGridOfPoints) {
  for (double h : {0.1, 1.0, 7.0}) {
    std::vector<Vec3> grid;
    for (int i = 0; i < 60; ++i)
      for (int j = 0; j < 40; ++j) grid.push_back({i * h, j * h, 0.3 * h * ((i + j) % 2)});
    // Every point's nearest neighbours lie sqrt(1 + 0.09) h away (one step, across the zigzag).
    EXPECT_NEAR(point_spacing(grid), h * std::sqrt(1.09), 1e-9 * h) << h;
    // Duplicates are not neighbours.
    std::vector<Vec3> twice = grid;
    twice.insert(twice.end(), grid.begin(), grid.end());
    EXPECT_NEAR(point_spacing(twice), h * std::sqrt(1.09), 1e-9 * h) << h;
  }
}

TEST(PointSpacing, ShrinksAsThePointsGrowDenser) {
  const double sparse = point_spacing(sphere_points(2000, 50)),
               dense = point_spacing(sphere_points(32000, 50));
  // 16 times the points on the same area: a quarter of the spacing, give or take the sampling.
  EXPECT_NEAR(dense / sparse, 0.25, 0.03);
}

TEST(PointsSurface, SpherePointsGiveAClosedBallOfTheRightVolume) {
  PointsSurfaceOptions opt;
  opt.voxel = 1;
  const PointsSurface s = surface_from_points(sphere_points(12000, 30), opt);
  ASSERT_EQ(s.failure, PointsFailure::None);
  expect_one_closed_part(s.mesh);
  EXPECT_EQ(euler_characteristic(s.mesh), 2);
  const double ball = 4.0 / 3.0 * kPi * 30 * 30 * 30;
  EXPECT_NEAR(signed_volume(s.mesh) / ball, 1.0, 0.03);
  // Every vertex within a voxel or so of the sphere.
  for (const Vec3& v : s.mesh.vertices) ASSERT_NEAR(norm(v), 30, 1.0);
  EXPECT_GE(s.radius, 2.5 * s.spacing);
}

TEST(PointsSurface, TorusKeepsItsHole) {
  PointsSurfaceOptions opt;
  opt.voxel = 1;
  const PointsSurface s = surface_from_points(torus_points(25000, 30, 10), opt);
  ASSERT_EQ(s.failure, PointsFailure::None);
  expect_one_closed_part(s.mesh);
  EXPECT_EQ(euler_characteristic(s.mesh), 0);  // genus 1
  const double torus = 2 * kPi * kPi * 30 * 10 * 10;
  EXPECT_NEAR(signed_volume(s.mesh) / torus, 1.0, 0.04);
}

TEST(PointsSurface, ShadowIsClosedByGrowingTheBalls) {
  // A cap of the sphere 18 mm across holds no points (a scanner's shadow): the first balls
  // leave it open, larger ones close it, and the ball is whole.
  std::vector<Vec3> points;
  for (const Vec3& p : sphere_points(12000, 30))
    if (norm(p - Vec3{0, 0, 30}) > 9) points.push_back(p);
  PointsSurfaceOptions opt;
  opt.voxel = 1;
  const PointsSurface s = surface_from_points(points, opt);
  ASSERT_EQ(s.failure, PointsFailure::None);
  expect_one_closed_part(s.mesh);
  EXPECT_GT(s.radius, 4.5);
  EXPECT_NEAR(signed_volume(s.mesh) / (4.0 / 3.0 * kPi * 30 * 30 * 30), 1.0, 0.03);
  // Balls of at most 4 mm leave the hole open: dense points around a gap, not sparse ones.
  opt.max_radius = 4;
  EXPECT_EQ(surface_from_points(points, opt).failure, PointsFailure::OpenGap);
}

TEST(PointsSurface, TooFewPointsFail) {
  PointsSurfaceOptions opt;
  const PointsSurface s = surface_from_points(sphere_points(999, 40), opt);
  EXPECT_EQ(s.failure, PointsFailure::TooFew);
  EXPECT_TRUE(s.mesh.triangles.empty());
}

TEST(PointsSurface, PointsTooSparseForTheLargestBallFail) {
  PointsSurfaceOptions opt;
  opt.voxel = 2;
  opt.max_radius = 4;  // 2000 points on this sphere lie about 3 mm apart
  const PointsSurface s = surface_from_points(sphere_points(2000, 40), opt);
  EXPECT_EQ(s.failure, PointsFailure::TooSparse);
  EXPECT_DOUBLE_EQ(s.radius, 4.0);
  opt.max_radius = 0;  // up to a quarter of the size: closes
  EXPECT_EQ(surface_from_points(sphere_points(2000, 40), opt).failure, PointsFailure::None);
}

TEST(PointsSurface, SeveralSeparateObjectsFail) {
  std::vector<Vec3> points;
  for (int k = 0; k < 3; ++k)
    for (const Vec3& p : sphere_points(6000, 20, Vec3{100.0 * k, 0, 0}, 7 + k)) points.push_back(p);
  PointsSurfaceOptions opt;
  opt.voxel = 1;
  const PointsSurface s = surface_from_points(points, opt);
  EXPECT_EQ(s.failure, PointsFailure::ManyParts);
  EXPECT_NEAR(s.kept_share, 1.0 / 3.0, 0.05);
}

}  // namespace
}  // namespace sherd
