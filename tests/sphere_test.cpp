#include "sherd/fracture/sphere.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "sherd/base/rng.h"

namespace sherd {
namespace {

constexpr double kPi = std::numbers::pi;

Vec3 on_equator(double phi) { return {std::cos(phi), std::sin(phi), 0}; }

TEST(Sphere, ArcLengthOfKnownPairs) {
  EXPECT_NEAR(arc_length({1, 0, 0}, {0, 1, 0}), kPi / 2, 1e-15);
  EXPECT_NEAR(arc_length({1, 0, 0}, {-1, 0, 0}), kPi, 1e-15);
  EXPECT_EQ(arc_length({0, 0, 1}, {0, 0, 1}), 0.0);
  EXPECT_NEAR(arc_length({1, 0, 0}, on_equator(1e-9)), 1e-9, 1e-22);
  EXPECT_NEAR(arc_length({1, 0, 0}, on_equator(kPi - 1e-9)), kPi - 1e-9, 1e-15);
}

TEST(Sphere, TriangleAreaIsSignedByOrientation) {
  const Vec3 x{1, 0, 0}, y{0, 1, 0}, z{0, 0, 1};
  EXPECT_NEAR(spherical_triangle_area(x, y, z), kPi / 2, 1e-14);
  EXPECT_NEAR(spherical_triangle_area(x, z, y), -kPi / 2, 1e-14);
}

TEST(SphericalPolygon, AreaOfOctantIsHalfPi) {
  EXPECT_NEAR(spherical_polygon_area({{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}), kPi / 2, 1e-14);
}

TEST(SphericalPolygon, ReversedOctantIsTheRestOfTheSphere) {
  EXPECT_NEAR(spherical_polygon_area({{1, 0, 0}, {0, 0, 1}, {0, 1, 0}}), 4 * kPi - kPi / 2, 1e-13);
}

TEST(SphericalPolygon, EquatorSquareIsAHemisphere) {
  const std::vector<Vec3> north{{1, 0, 0}, {0, 1, 0}, {-1, 0, 0}, {0, -1, 0}};
  EXPECT_NEAR(spherical_polygon_area(north), 2 * kPi, 1e-13);
  const std::vector<Vec3> south{{1, 0, 0}, {0, -1, 0}, {-1, 0, 0}, {0, 1, 0}};
  EXPECT_NEAR(spherical_polygon_area(south), 2 * kPi, 1e-13);
}

TEST(SphericalPolygon, LuneAreaIsTwiceItsAngle) {
  // Lune between meridians at 0.3 and 1.5 rad, pole to pole via mid-arc points.
  const double a = 0.3, b = 1.5;
  const std::vector<Vec3> lune{{0, 0, 1}, on_equator(a), {0, 0, -1}, on_equator(b)};
  EXPECT_NEAR(spherical_polygon_area(lune), 2 * (b - a), 1e-13);
  const std::vector<Vec3> rest{{0, 0, 1}, on_equator(b), {0, 0, -1}, on_equator(a)};
  EXPECT_NEAR(spherical_polygon_area(rest), 4 * kPi - 2 * (b - a), 1e-13);
}

TEST(SphericalPolygon, SmallCapAreaMatchesFormula) {
  // A fine regular polygon approximates a cap of polar angle t: 2 pi (1 - cos t).
  const double t = 2.5;  // larger than a hemisphere
  std::vector<Vec3> ring;
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    double phi = 2 * kPi * i / n;
    ring.push_back({std::sin(t) * std::cos(phi), std::sin(t) * std::sin(phi), std::cos(t)});
  }
  EXPECT_NEAR(spherical_polygon_area(ring), 2 * kPi * (1 - std::cos(t)), 1e-6);
}

TEST(SphericalPolygon, AreaIsRotationInvariant) {
  Rng rng(7);
  std::vector<Vec3> quad;
  for (const Vec3& v : {Vec3{1, 0, 0}, Vec3{0, 1, 0}, Vec3{-1, 0, 0.1}, Vec3{0, -1, 0.2}})
    quad.push_back(normalized(v));
  const double area = spherical_polygon_area(quad);
  EXPECT_GT(area, 0.5);
  EXPECT_LT(area, 4 * kPi - 0.5);
  for (int k = 0; k < 100; ++k) {
    const Mat3 r = rng.rotation();
    std::vector<Vec3> q;
    for (const Vec3& v : quad) q.push_back(r * v);
    EXPECT_NEAR(spherical_polygon_area(q), area, 1e-12);
  }
}

TEST(SphericalPolygon, ConvexContainment) {
  const std::vector<Vec3> octant{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  EXPECT_TRUE(convex_polygon_contains(octant, normalized({1, 1, 1})));
  EXPECT_FALSE(convex_polygon_contains(octant, normalized({-1, 1, 1})));
  EXPECT_FALSE(convex_polygon_contains(octant, normalized({-1, -1, -1})));
  EXPECT_TRUE(convex_polygon_contains(octant, {1, 0, 0}));  // on a vertex, within tol
  const std::vector<Vec3> north{{1, 0, 0}, {0, 1, 0}, {-1, 0, 0}, {0, -1, 0}};
  EXPECT_TRUE(convex_polygon_contains(north, {0, 0, 1}));
  EXPECT_FALSE(convex_polygon_contains(north, {0, 0, -1}));
}

TEST(Rotation, EulerDegreesAboutXThenYThenZ) {
  const Vec3 v = rotation_from_euler_degrees({90, 0, 0}) * Vec3{0, 1, 0};
  EXPECT_NEAR(v.z, 1, 1e-15);
  // x first: y -> z; then y by 90: z -> x.
  const Vec3 w = rotation_from_euler_degrees({90, 90, 0}) * Vec3{0, 1, 0};
  EXPECT_NEAR(w.x, 1, 1e-15);
  const Vec3 u = rotation_from_euler_degrees({0, 0, 90}) * Vec3{1, 0, 0};
  EXPECT_NEAR(u.y, 1, 1e-15);
}

}  // namespace
}  // namespace sherd
