#include "sherd/puzzle/engrave.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "magnet_fixtures.h"
#include "sherd/base/errors.h"
#include "sherd/fracture/spherical_polygon.h"
#include "sherd/mesh/measure.h"

namespace sherd {
namespace {

TEST(SevenSegment, SegmentCountsOfDigits) {
  // 8 lights every segment, 1 two, 0 six.
  EXPECT_EQ(seven_segment_boxes("8", 7, 1).size(), 7u);
  EXPECT_EQ(seven_segment_boxes("1", 7, 1).size(), 2u);
  EXPECT_EQ(seven_segment_boxes("10", 7, 1).size(), 8u);
  EXPECT_THROW(seven_segment_boxes("1a", 7, 1), ConfigError);
}

TEST(SevenSegment, TextIsCentredAndAsTallAsAsked) {
  auto boxes = seven_segment_boxes("808", 7, 1);  // lit from the left edge to the right edge
  double x0 = 1e9, x1 = -1e9, y0 = 1e9, y1 = -1e9;
  for (const auto& b : boxes)
    x0 = std::min(x0, b[0]), y0 = std::min(y0, b[1]), x1 = std::max(x1, b[2]),
    y1 = std::max(y1, b[3]);
  EXPECT_NEAR(x0 + x1, 0, 1e-12);
  EXPECT_NEAR(y1 - y0, 7, 1e-12);
}

TEST(Engrave, NumberSitsOnTheInnerFaceAwayFromHolesAndIsShallow) {
  const TriMesh shell = testing::sphere_shell(100, 110, 90);
  const Bvh bvh = build_bvh(shell);
  const auto outline = testing::ragged_fragment({1, 0.2, 0.3}, 0.4);
  const Vec3 c = normalized(interior_point(outline));
  std::vector<HoleCylinder> holes{{c, 98, 104.5, 3.1}};
  EngraveOptions opt;
  auto e = engrave_number(12, outline, bvh, holes, 0.4, opt);
  ASSERT_TRUE(e.has_value());
  EXPECT_EQ(e->text, "12");
  EXPECT_EQ(e->solids.size(), 7u);  // 1: two segments, 2: five
  EXPECT_NEAR(norm(e->centre), 100, 0.1);
  for (const TriMesh& m : e->solids) {
    EXPECT_GT(signed_volume(m), 0);  // outward
    for (const Vec3& v : m.vertices) {
      EXPECT_LE(norm(v), 100 + opt.depth + 0.05);  // never deeper than the engraving depth
      EXPECT_GE(norm(v), 100 - 1.2);
      const double off_axis = norm(v - dot(v, c) * c);
      EXPECT_GT(off_axis, 3.1 + opt.hole_gap - 0.01);  // clear of the hole
    }
  }
  EXPECT_FALSE(e->solids.empty());
}

TEST(Engrave, NoRoomGivesNothing) {
  const Bvh bvh = build_bvh(testing::sphere_shell(100, 110, 60));
  EXPECT_FALSE(
      engrave_number(5, testing::ragged_fragment({1, 0, 0}, 0.03), bvh, {}, 0, EngraveOptions{})
          .has_value());
}

}  // namespace
}  // namespace sherd

namespace sherd {
namespace {

TEST(GuideLines, GroovesTraceSharedEdgesOnceAndStraddleTheCore) {
  const Bvh core = build_bvh(testing::sphere(99.5, 91));  // odd: no mesh edge along the equator
  // Two hemispheres share the equator: its edges are grooved once.
  std::vector<Vec3> top;
  for (int i = 0; i < 8; ++i)
    top.push_back({std::cos(i * std::numbers::pi / 4), std::sin(i * std::numbers::pi / 4), 0});
  std::vector<Vec3> bottom(top.rbegin(), top.rend());
  GuideLineOptions opt;
  auto grooves = guide_line_grooves({top, bottom}, core, opt);
  const double circumference = 2 * std::numbers::pi * 99.5;
  EXPECT_GE(static_cast<double>(grooves.size()), circumference / opt.segment);
  EXPECT_LE(static_cast<double>(grooves.size()), circumference / opt.segment + 8);
  double length = 0;
  for (const TriMesh& g : grooves) {
    EXPECT_GT(signed_volume(g), 0);
    double lo = 1e9, hi = 0;
    for (const Vec3& v : g.vertices) {
      lo = std::min(lo, std::hypot(v.x, v.y)), hi = std::max(hi, std::hypot(v.x, v.y));
      EXPECT_LE(std::abs(v.z), opt.width / 2 + 1e-9);
    }
    EXPECT_LT(lo, 99.5 - opt.depth + 0.05);
    EXPECT_GT(hi, 99.5);
    // Each box reaches width / 2 past both ends of its stretch.
    length += distance(g.vertices[0], g.vertices[2]) * 99.5 / norm(g.vertices[0]) - opt.width;
  }
  EXPECT_NEAR(length, circumference, 0.01 * circumference);
}

// Boxes that only touched face to face left the rendered core with coincident
// vertices (not closed): neighbours along an edge, and the edges meeting at a
// vertex, must overlap by about a groove width.
TEST(GuideLines, NeighbouringGroovesOverlapByAWidth) {
  const Bvh core = build_bvh(testing::sphere(99.5, 91));
  std::vector<Vec3> top;
  for (int i = 0; i < 8; ++i)
    top.push_back({std::cos(i * std::numbers::pi / 4), std::sin(i * std::numbers::pi / 4), 0});
  GuideLineOptions opt;
  auto grooves = guide_line_grooves({top}, core, opt);
  ASSERT_GT(grooves.size(), 8u);
  // Each box's angular span about z along the equator, start to end.
  std::vector<std::pair<double, double>> spans;
  for (const TriMesh& g : grooves) {
    auto angle = [](const Vec3& v) { return std::atan2(v.y, v.x); };
    double a0 = angle(g.vertices[0]), a1 = angle(g.vertices[2]);
    if (a1 < a0) a1 += 2 * std::numbers::pi;
    spans.push_back({a0, a1});
  }
  std::sort(spans.begin(), spans.end());
  const double want = opt.width / 99.5;  // radians on the core
  for (std::size_t i = 0; i < spans.size(); ++i) {
    const auto& next = spans[(i + 1) % spans.size()];
    const double next_start = next.first + (i + 1 == spans.size() ? 2 * std::numbers::pi : 0);
    const double overlap = spans[i].second - next_start;
    EXPECT_NEAR(overlap, want, 0.05 * want) << "box " << i;
  }
}

}  // namespace
}  // namespace sherd
