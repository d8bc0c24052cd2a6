#include "sherd/fracture/spherical_polygon.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "sherd/base/rng.h"
#include "sherd/fracture/fractal_curve.h"
#include "sherd/fracture/sphere.h"

namespace sherd {
namespace {

constexpr double kPi = std::numbers::pi;

// Gnomonic point around the north pole: great arcs map to straight lines.
Vec3 g(double x, double y) { return normalized(Vec3{x, y, 1}); }

// Hand formula: solid angle of the gnomonic rectangle [x1, x2] x [y1, y2].
double rect_area(double x1, double x2, double y1, double y2) {
  auto f = [](double x, double y) { return std::atan(x * y / std::sqrt(1 + x * x + y * y)); };
  return f(x2, y2) - f(x1, y2) - f(x2, y1) + f(x1, y1);
}

std::vector<Vec3> octant() { return {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}; }
std::vector<Vec3> lune() { return {{0, 0, 1}, {1, 0, 0}, {0, 0, -1}, {0, 1, 0}}; }
std::vector<Vec3> square() { return {g(-0.2, -0.2), g(0.2, -0.2), g(0.2, 0.2), g(-0.2, 0.2)}; }
// The square with a notch cut down from its top edge to y = -0.1.
std::vector<Vec3> notched() {
  return {g(-0.2, -0.2), g(0.2, -0.2),   g(0.2, 0.2),   g(0.05, 0.2),
          g(0.05, -0.1), g(-0.05, -0.1), g(-0.05, 0.2), g(-0.2, 0.2)};
}
// Regular polygon on the great circle spanned by e1, e2 (left side: e1 x e2 ... reversed).
std::vector<Vec3> great_circle(const Vec3& e1, const Vec3& e2, int k, double offset) {
  std::vector<Vec3> out;
  for (int i = 0; i < k; ++i) {
    const double t = 2 * kPi * i / k + offset;
    out.push_back(normalized(e1 * std::cos(t) + e2 * std::sin(t)));
  }
  return out;
}

double total_area(const std::vector<std::vector<Vec3>>& pieces) {
  double a = 0;
  for (const auto& p : pieces) a += spherical_polygon_area(p);
  return a;
}

TEST(SphericalPolygon, OctantIsSimpleCounterClockwiseQuarterHemisphere) {
  EXPECT_TRUE(is_simple(octant()));
  EXPECT_NEAR(signed_area(octant()), kPi / 2, 1e-12);
  EXPECT_NEAR(signed_area(reversed(octant())), -kPi / 2, 1e-12);
  EXPECT_TRUE(is_counter_clockwise(octant()));
  EXPECT_TRUE(polygon_contains(octant(), normalized(Vec3{1, 1, 1})));
  EXPECT_FALSE(polygon_contains(octant(), normalized(Vec3{-1, 1, 1})));
  EXPECT_FALSE(polygon_contains(octant(), normalized(Vec3{-1, -1, -1})));
  EXPECT_TRUE(polygon_contains(reversed(octant()), normalized(Vec3{-1, -1, -1})));
  const auto c = hemisphere_centre(octant());
  ASSERT_TRUE(c.has_value());
  EXPECT_GT(dot(*c, normalized(Vec3{1, 1, 1})), 0.9);
  EXPECT_FALSE(hemisphere_centre(reversed(octant())).has_value());
}

TEST(SphericalPolygon, LuneHasAntipodalCornersAndAreaPi) {
  EXPECT_TRUE(is_simple(lune()));
  EXPECT_NEAR(spherical_polygon_area(lune()), kPi, 1e-12);
  EXPECT_FALSE(hemisphere_centre(lune()).has_value());
  EXPECT_TRUE(polygon_contains(lune(), normalized(Vec3{1, 1, 0.3})));
  EXPECT_TRUE(polygon_contains(lune(), normalized(Vec3{0.2, 0.9, -0.5})));
  EXPECT_FALSE(polygon_contains(lune(), normalized(Vec3{1, -1, 0})));
  EXPECT_FALSE(polygon_contains(lune(), normalized(Vec3{-1, -1, 0.2})));
  const Vec3 site = interior_point(lune());
  EXPECT_TRUE(polygon_contains(lune(), site));
}

TEST(SphericalPolygon, NotchedSquareAreaAndContainment) {
  const auto p = notched();
  EXPECT_TRUE(is_simple(p));
  EXPECT_NEAR(spherical_polygon_area(p),
              rect_area(-0.2, 0.2, -0.2, 0.2) - rect_area(-0.05, 0.05, -0.1, 0.2), 1e-13);
  EXPECT_FALSE(polygon_contains(p, g(0, 0.1)));     // in the notch
  EXPECT_TRUE(polygon_contains(p, g(-0.12, 0.1)));  // in an arm
  EXPECT_TRUE(polygon_contains(p, g(0, -0.15)));    // in the base
  const Vec3 site = interior_point(p);
  EXPECT_TRUE(polygon_contains(p, site));
  EXPECT_GT(distance_to_arc(site, g(0.05, -0.1), g(-0.05, -0.1)), 0.01);
}

TEST(SphericalPolygon, BowTieAndDuplicateVertexAreNotSimple) {
  EXPECT_FALSE(is_simple({g(-0.2, -0.2), g(0.2, 0.2), g(0.2, -0.2), g(-0.2, 0.2)}));
  auto dup = octant();
  dup.insert(dup.begin() + 1, normalized(Vec3{0, 1, 1e-13}));
  EXPECT_FALSE(is_simple(dup));
  EXPECT_TRUE(is_simple(remove_near_duplicates(dup)));
  EXPECT_EQ(remove_near_duplicates(dup).size(), 3u);
}

TEST(SphericalPolygon, NearlyCollinearVertexKeepsAreaAndSimplicity) {
  auto p = octant();
  p.insert(p.begin() + 1, normalized(Vec3{1, 1, 1e-12}));
  EXPECT_TRUE(is_simple(p));
  EXPECT_NEAR(spherical_polygon_area(p), kPi / 2, 1e-10);
  EXPECT_TRUE(polygon_contains(p, normalized(Vec3{1, 1, 0.01})));
  EXPECT_FALSE(polygon_contains(p, normalized(Vec3{1, 1, -0.01})));
}

TEST(SphericalPolygon, ArcsCrossingAndTouching) {
  EXPECT_EQ(arcs_cross(g(-0.1, 0), g(0.1, 0), g(0, -0.1), g(0, 0.1)), ArcCrossing::kCross);
  EXPECT_EQ(arcs_cross(g(-0.1, 0), g(0.1, 0), -g(0, -0.1), -g(0, 0.1)), ArcCrossing::kNone);
  EXPECT_EQ(arcs_cross(g(-0.1, 0), g(0.1, 0), g(0, 0), g(0, 0.1)), ArcCrossing::kDegenerate);
  EXPECT_EQ(arcs_cross(g(-0.1, 0), g(0.1, 0), g(0.2, 0), g(0.3, 0)), ArcCrossing::kNone);
  const Vec3 x = arc_crossing_point(g(-0.1, 0), g(0.1, 0), g(0, -0.1), g(0, 0.1));
  EXPECT_NEAR(arc_length(x, Vec3{0, 0, 1}), 0, 1e-15);
}

TEST(SphericalPolygon, SquareSplitByGreatCircleInEqualHalves) {
  // The great circle x = 0, running so that +x is on its left.
  const auto curve = great_circle({0, 1, 0}, {0, 0, 1}, 8, 0.1);
  const auto split = split_by_curve(square(), curve);
  ASSERT_TRUE(split.has_value());
  const double half = rect_area(0, 0.2, -0.2, 0.2);
  EXPECT_NEAR(spherical_polygon_area(split->inside), half, 1e-12);
  EXPECT_NEAR(spherical_polygon_area(split->outside), half, 1e-12);
  EXPECT_TRUE(is_simple(split->inside));
  EXPECT_TRUE(is_simple(split->outside));
  EXPECT_TRUE(polygon_contains(split->inside, g(0.1, 0)));
  EXPECT_TRUE(polygon_contains(split->outside, g(-0.1, 0)));
  const auto in = clip_to_curve(square(), curve, CurveSide::kInside);
  ASSERT_EQ(in.status, ClipResult::Status::kOk);
  EXPECT_EQ(in.crossings, 2);
  ASSERT_EQ(in.pieces.size(), 1u);
  EXPECT_NEAR(spherical_polygon_area(in.pieces[0]), half, 1e-12);
}

TEST(SphericalPolygon, NotchedSquareClippedAcrossArmsGivesTwoTips) {
  // The great circle through gnomonic line y = 0.1, running towards -x: its
  // left is y < 0.1.
  const auto curve = great_circle({1, 0, 0}, normalized(Vec3{0, 0.1, 1}), 16, 0.05);
  const auto out = clip_to_curve(notched(), curve, CurveSide::kOutside);
  ASSERT_EQ(out.status, ClipResult::Status::kOk);
  EXPECT_EQ(out.crossings, 4);
  ASSERT_EQ(out.pieces.size(), 2u);
  const double tip = rect_area(0.05, 0.2, 0.1, 0.2);
  EXPECT_NEAR(spherical_polygon_area(out.pieces[0]), tip, 1e-12);
  EXPECT_NEAR(spherical_polygon_area(out.pieces[1]), tip, 1e-12);
  const auto in = clip_to_curve(notched(), curve, CurveSide::kInside);
  ASSERT_EQ(in.status, ClipResult::Status::kOk);
  ASSERT_EQ(in.pieces.size(), 1u);
  EXPECT_NEAR(spherical_polygon_area(in.pieces[0]), spherical_polygon_area(notched()) - 2 * tip,
              1e-12);
  EXPECT_TRUE(is_simple(in.pieces[0]));
  EXPECT_FALSE(split_by_curve(notched(), curve).has_value());  // one side in two pieces
}

TEST(SphericalPolygon, CurveMissingOrInsideThePolygon) {
  const auto equator = great_circle({1, 0, 0}, {0, 1, 0}, 12, 0.0);  // left: north
  auto in = clip_to_curve(square(), equator, CurveSide::kInside);
  ASSERT_EQ(in.pieces.size(), 1u);
  EXPECT_NEAR(spherical_polygon_area(in.pieces[0]), spherical_polygon_area(square()), 1e-14);
  EXPECT_TRUE(clip_to_curve(square(), equator, CurveSide::kOutside).pieces.empty());
  const std::vector<Vec3> small{g(-0.05, -0.05), g(0.05, -0.05), g(0, 0.05)};
  in = clip_to_curve(square(), small, CurveSide::kInside);
  ASSERT_EQ(in.pieces.size(), 1u);
  EXPECT_NEAR(spherical_polygon_area(in.pieces[0]), spherical_polygon_area(small), 1e-14);
  EXPECT_EQ(clip_to_curve(square(), small, CurveSide::kOutside).status, ClipResult::Status::kHole);
}

TEST(SphericalPolygon, ClipByRandomCurvesConservesArea) {
  FractalOptions opt;
  opt.amplitude = 0.3;
  int clipped = 0;
  for (std::uint64_t seed = 1; seed <= 300; ++seed) {
    Rng rng(seed);
    const auto curve = random_fractal_polygon(opt, rng);
    if (!is_simple(curve)) continue;
    const auto in = clip_to_curve(notched(), curve, CurveSide::kInside);
    const auto out = clip_to_curve(notched(), curve, CurveSide::kOutside);
    if (in.status != ClipResult::Status::kOk || out.status != ClipResult::Status::kOk) continue;
    EXPECT_NEAR(total_area(in.pieces) + total_area(out.pieces), spherical_polygon_area(notched()),
                1e-12)
        << "seed " << seed;
    for (const auto& p : in.pieces) EXPECT_TRUE(is_simple(p)) << "seed " << seed;
    for (const auto& p : out.pieces) EXPECT_TRUE(is_simple(p)) << "seed " << seed;
    if (in.crossings > 0) ++clipped;
  }
  EXPECT_GT(clipped, 10);
}

}  // namespace
}  // namespace sherd
