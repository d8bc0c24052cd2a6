#include "sherd/mesh/raycast.h"

#include <gtest/gtest.h>

#include <cmath>

#include "mesh_fixtures.h"
#include "sherd/base/rng.h"
#include "sherd/mesh/measure.h"
#include "sherd/mesh/topology.h"
#include "sherd/mesh/urn.h"

namespace sherd {
namespace {

using test::cube;

// An L-shaped solid (three unit cubes' worth) made of a 2 x 2 x 1 block minus
// one quarter: its bounding-box centre (1, 1, 0.5) lies on the notch's edge;
// we shift the notch so the centre is strictly outside.
TriMesh l_shape() {
  // Union of two boxes [0,3]x[0,1]x[0,1] and [0,1]x[0,3]x[0,1], as a closed polyhedron.
  TriMesh m;
  const double xy[6][2] = {{0, 0}, {3, 0}, {3, 1}, {1, 1}, {1, 3}, {0, 3}};
  for (int z = 0; z < 2; ++z)
    for (auto& p : xy) m.vertices.push_back({p[0], p[1], double(z)});
  // Bottom (z = 0, facing down) and top, as fans of the two convex parts.
  const std::uint32_t quads[2][4] = {{0, 1, 2, 3}, {0, 3, 4, 5}};
  for (auto& q : quads) {
    m.triangles.push_back({q[0], q[2], q[1]});
    m.triangles.push_back({q[0], q[3], q[2]});
    m.triangles.push_back({q[0] + 6, q[1] + 6, q[2] + 6});
    m.triangles.push_back({q[0] + 6, q[2] + 6, q[3] + 6});
  }
  for (std::uint32_t i = 0; i < 6; ++i) {
    std::uint32_t j = (i + 1) % 6;
    m.triangles.push_back({i, j, j + 6});
    m.triangles.push_back({i, j + 6, i + 6});
  }
  return m;
}

TEST(Raycast, LShapeIsClosedSolid) {
  TopologyReport r = analyze(l_shape());
  EXPECT_TRUE(r.closed());
  EXPECT_TRUE(r.consistently_oriented);
  EXPECT_NEAR(r.volume, 5.0, 1e-12);
}

TEST(Raycast, HitsThroughCubeAreSorted) {
  Bvh bvh = build_bvh(cube());
  auto hits = ray_hits(bvh, {0.3, 0.4, -2}, {0, 0, 1});
  ASSERT_EQ(hits.size(), 2u);
  EXPECT_NEAR(hits[0], 2, 1e-12);
  EXPECT_NEAR(hits[1], 3, 1e-12);
  EXPECT_TRUE(ray_hits(bvh, {0.3, 0.4, -2}, {0, 0, -1}).empty());
  EXPECT_TRUE(ray_hits(bvh, {5, 5, -2}, {0, 0, 1}).empty());
}

TEST(Raycast, InsideMatchesBoxTestOnRandomPoints) {
  TriMesh m = cube({-1, -2, -3}, 2);
  Bvh bvh = build_bvh(m);
  Rng rng(7);
  int inside = 0;
  for (int i = 0; i < 2000; ++i) {
    Vec3 p{-1.5 + 3 * rng.uniform(), -2.5 + 3 * rng.uniform(), -3.5 + 3 * rng.uniform()};
    bool want = p.x > -1 && p.x < 1 && p.y > -2 && p.y < 0 && p.z > -3 && p.z < -1;
    EXPECT_EQ(is_inside(bvh, p), want) << p.x << " " << p.y << " " << p.z;
    inside += want;
  }
  EXPECT_GT(inside, 100);
}

TEST(Raycast, InsideOnGridAlignedWithEdges) {
  // Points on the cube's diagonal planes send rays through shared edges.
  Bvh bvh = build_bvh(cube());
  EXPECT_TRUE(is_inside(bvh, {0.5, 0.5, 0.5}));
  EXPECT_TRUE(is_inside(bvh, {0.25, 0.25, 0.25}));
  EXPECT_FALSE(is_inside(bvh, {1.5, 0.5, 0.5}));
  EXPECT_FALSE(is_inside(bvh, {-0.5, -0.5, -0.5}));
}

TEST(Raycast, DistanceToSurface) {
  Bvh bvh = build_bvh(cube());
  EXPECT_NEAR(distance_to_surface(bvh, {0.5, 0.5, 0.5}), 0.5, 1e-12);
  EXPECT_NEAR(distance_to_surface(bvh, {0.5, 0.5, 3}), 2, 1e-12);
  EXPECT_NEAR(distance_to_surface(bvh, {2, 2, 0.5}), std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(distance_to_surface(bvh, {2, 2, 2}), std::sqrt(3.0), 1e-12);
  Vec3 q = closest_point(bvh, {0.2, 0.9, 0.5});
  EXPECT_NEAR(q.y, 1, 1e-12);
}

TEST(Raycast, FirstHitIsTheNearestOfAllHits) {
  UrnProfile p;
  p.outer = {{40, 0}, {60, 50}, {45, 100}};
  Bvh bvh = build_bvh(make_urn(p, 3000));
  Rng rng(5);
  int hit = 0;
  for (int i = 0; i < 500; ++i) {
    Vec3 o{-80 + 160 * rng.uniform(), -80 + 160 * rng.uniform(), -20 + 140 * rng.uniform()};
    Vec3 d{rng.uniform() - 0.5, rng.uniform() - 0.5, rng.uniform() - 0.5};
    auto all = ray_hits(bvh, o, d);
    double first = first_hit(bvh, o, d);
    if (all.empty()) {
      EXPECT_TRUE(std::isinf(first));
    } else {
      EXPECT_DOUBLE_EQ(first, all.front());
      ++hit;
    }
  }
  EXPECT_GT(hit, 100);  // the rays do reach the urn
  EXPECT_TRUE(std::isinf(first_hit(build_bvh(cube()), {0.3, 0.4, -2}, {0, 0, -1})));
  EXPECT_NEAR(first_hit(build_bvh(cube()), {0.3, 0.4, -2}, {0, 0, 1}), 2, 1e-12);
}

TEST(Raycast, LineHitsBeyondAreThePositiveLineHitsWhenOIsClear) {
  UrnProfile p;
  p.outer = {{40, 0}, {60, 50}, {45, 100}};
  TriMesh urn = make_urn(p, 3000);
  for (auto& v : urn.vertices) v.z -= 50;  // O in the cavity, mid-height
  Bvh bvh = build_bvh(urn);
  ASSERT_TRUE(clear_around_origin(bvh, 5));
  EXPECT_FALSE(clear_around_origin(bvh, 80)) << "the wall lies within 80 mm of O";
  Rng rng(9);
  for (int i = 0; i < 200; ++i) {
    Vec3 o{4 * rng.signed_unit(), 4 * rng.signed_unit(), 4 * rng.signed_unit()};
    Vec3 d = rng.unit_vector();
    std::vector<double> all = line_hits(bvh, o, d), positive;
    for (double t : all)
      if (t > 0) positive.push_back(t);
    std::vector<double> beyond = line_hits_beyond(bvh, o, d, true);
    ASSERT_EQ(beyond.size(), positive.size());
    for (std::size_t k = 0; k < beyond.size(); ++k) EXPECT_NEAR(beyond[k], positive[k], 1e-9);
    EXPECT_EQ(beyond.size() % 2, 0u) << "entries and exits pair up from a point outside";
  }
  EXPECT_FALSE(clear_around_origin(build_bvh(cube()), 0.1)) << "O is a corner of the unit cube";
}

TEST(Raycast, DistanceMatchesBruteForceOnUrn) {
  UrnProfile p;
  p.outer = {{40, 0}, {60, 50}, {45, 100}};
  TriMesh m = make_urn(p, 3000);
  Bvh bvh = build_bvh(m);
  Rng rng(3);
  for (int i = 0; i < 50; ++i) {
    Vec3 q{-80 + 160 * rng.uniform(), -80 + 160 * rng.uniform(), -20 + 140 * rng.uniform()};
    double brute = 1e300;
    for (const auto& t : m.triangles) {
      // Sample the brute force through the BVH-free closest point of a one-triangle mesh.
      TriMesh one;
      one.vertices = {m.vertices[t[0]], m.vertices[t[1]], m.vertices[t[2]]};
      one.triangles = {{0, 1, 2}};
      brute = std::min(brute, distance_to_surface(build_bvh(one), q));
    }
    EXPECT_NEAR(distance_to_surface(bvh, q), brute, 1e-9);
  }
}

TEST(Raycast, FarthestInteriorPointOfCubeIsItsCentre) {
  TriMesh m = cube({10, 20, 30}, 4);
  Vec3 c = farthest_interior_point(m, build_bvh(m));
  EXPECT_NEAR(c.x, 12, 0.05);
  EXPECT_NEAR(c.y, 22, 0.05);
  EXPECT_NEAR(c.z, 32, 0.05);
}

TEST(Raycast, FarthestInteriorPointOfLShapeIsInside) {
  TriMesh m = l_shape();
  Bvh bvh = build_bvh(m);
  Box b = bounding_box(m);
  EXPECT_FALSE(is_inside(bvh, b.centre()));  // (1.5, 1.5, 0.5) is in the notch
  Vec3 c = farthest_interior_point(m, bvh);
  EXPECT_TRUE(is_inside(bvh, c));
  // The best any point of the L can do is 0.5 (half its thickness).
  EXPECT_NEAR(distance_to_surface(bvh, c), 0.5, 0.02);
}

TEST(Raycast, FarthestInteriorPointOfUrnIsInTheWall) {
  UrnProfile p;
  p.outer = {{60, 0}, {80, 60}, {60, 120}};
  TriMesh m = make_urn(p, 20000);
  Bvh bvh = build_bvh(m);
  EXPECT_FALSE(is_inside(bvh, bounding_box(m).centre()));  // the cavity
  Vec3 c = farthest_interior_point(m, bvh);
  EXPECT_TRUE(is_inside(bvh, c));
  EXPECT_GT(distance_to_surface(bvh, c), 4.5);  // about half the 10 mm wall or more
}

TEST(Raycast, ClusteredTrianglesAllFound) {
  // Triangles crowded towards x = 0 (geometric spacing) make midpoint splits
  // lopsided; every one must still be hit by a ray through it.
  TriMesh m;
  for (std::uint32_t k = 0; k < 400; ++k) {
    double x = std::pow(0.95, k);
    auto b = static_cast<std::uint32_t>(m.vertices.size());
    m.vertices.push_back({x, -1, -1});
    m.vertices.push_back({x, 1, -1});
    m.vertices.push_back({x, 0, 1});
    m.triangles.push_back({b, b + 1, b + 2});
  }
  Bvh bvh = build_bvh(m);
  EXPECT_EQ(ray_hits(bvh, {-1, 0.01, 0.02}, {1, 0, 0}).size(), 400u);
  for (std::uint32_t k = 0; k < 400; k += 37) {
    double x = std::pow(0.95, k);
    auto hits = ray_hits(bvh, {0.99 * x, 0.01, 0.02}, {1, 0, 0});
    ASSERT_EQ(hits.size(), k + 1);  // triangles 0..k lie at or beyond x
    EXPECT_NEAR(hits.front(), 0.01 * x, 1e-12);
  }
}

TEST(Raycast, EmptyMesh) {
  Bvh bvh = build_bvh(TriMesh{});
  EXPECT_TRUE(ray_hits(bvh, {}, {0, 0, 1}).empty());
  EXPECT_FALSE(is_inside(bvh, {}));
}

// Segments skew, parallel and overlapping, crossing, and shrunk to points.
TEST(SegmentDistance, MatchesTheGeometryOfEachCase) {
  EXPECT_NEAR(segment_distance({0, 0, 0}, {1, 0, 0}, {0.5, -1, 2}, {0.5, 1, 2}), 2, 1e-12);
  EXPECT_NEAR(segment_distance({0, 0, 0}, {2, 0, 0}, {1, 3, 0}, {3, 3, 0}), 3, 1e-12);
  EXPECT_NEAR(segment_distance({0, 0, 0}, {1, 0, 0}, {3, 0, 4}, {5, 0, 4}), std::hypot(2, 4),
              1e-12);
  EXPECT_NEAR(segment_distance({-1, 0, 0}, {1, 0, 0}, {0, -1, 0}, {0, 1, 0}), 0, 1e-12);
  EXPECT_NEAR(segment_distance({0, 0, 0}, {0, 0, 0}, {3, -1, 4}, {3, 1, 4}), 5, 1e-12);
  EXPECT_NEAR(segment_distance({1, 2, 2}, {1, 2, 2}, {0, 0, 0}, {0, 0, 0}), 3, 1e-12);
}

}  // namespace
}  // namespace sherd
