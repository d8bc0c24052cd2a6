#include "sherd/shell/decimate.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "shell_fixtures.h"
#include "sherd/mesh/measure.h"
#include "sherd/mesh/raycast.h"
#include "sherd/mesh/topology.h"
#include "sherd/mesh/urn.h"
#include "sherd/shell/offset.h"
#include "sherd/shell/shell.h"

namespace sherd {
namespace {

// The level set 10 mm inside the urn's outer wall closed by a fan, at 1 mm
// voxels: a lattice surface with creases where the fan meets the wall.
TriMesh urn_level_set() {
  UrnProfile profile = read_urn_profile(SHERD_SOURCE_DIR "/examples/saltdean-urn/profile.json");
  TriMesh wall = testing::urn_outer_surface(profile, 48, 1);
  // About 100 mm tall, tilted so that no face lies in a plane of the lattice.
  const double c = std::cos(0.3), s = std::sin(0.3);
  for (Vec3& v : wall.vertices) v = Vec3{v.x, c * v.y - s * v.z, s * v.y + c * v.z} * 0.35;
  wall = capped_copy(wall);
  return level_set_offsets(wall, 1.0, {6.0}, 0).surfaces.at(0);
}

// Largest distance from the points to the surface (brute force over its BVH).
double farthest(const std::vector<Vec3>& points, const TriMesh& surface) {
  const Bvh bvh = build_bvh(surface);
  double d = 0;
  for (const Vec3& p : points) d = std::max(d, distance_to_surface(bvh, p));
  return d;
}

// The corners, edge midpoints and centroid of every triangle.
std::vector<Vec3> samples(const TriMesh& m) {
  std::vector<Vec3> out = m.vertices;
  for (const auto& t : m.triangles) {
    const Vec3 &a = m.vertices[t[0]], &b = m.vertices[t[1]], &c = m.vertices[t[2]];
    out.insert(out.end(), {(a + b) / 2, (b + c) / 2, (c + a) / 2, (a + b + c) / 3});
  }
  return out;
}

// Closed, oriented, manifold, as many parts, far fewer triangles and within the bound.
void expect_simplified_within(const TriMesh& level, const TriMesh& s, double bound) {
  const TopologyReport before = analyze(level);
  const TopologyReport r = analyze(s);
  EXPECT_TRUE(r.closed()) << r.summary();
  EXPECT_TRUE(r.consistently_oriented) << r.summary();
  EXPECT_EQ(r.non_manifold_edges, 0u);
  EXPECT_EQ(r.components, before.components);
  EXPECT_LT(s.triangles.size(), level.triangles.size() / 4) << r.summary();
  EXPECT_NEAR(r.volume, before.volume, 0.002 * before.volume);
  // The level set's vertices and its triangles' centroids lie within the
  // bound of the simplified surface (what the collapses keep); elsewhere, on
  // edges across the lattice's creases, the two surfaces part by a little more.
  std::vector<Vec3> kept = level.vertices;
  for (const auto& t : level.triangles)
    kept.push_back((level.vertices[t[0]] + level.vertices[t[1]] + level.vertices[t[2]]) / 3);
  EXPECT_LE(farthest(kept, s), bound * 1.001);
  EXPECT_LE(farthest(samples(level), s), 2.5 * bound);
  EXPECT_LE(farthest(samples(s), level), 2.5 * bound);
}

TEST(SimplifyClosed, LevelSetStaysClosedOrientedAndWithinTheBound) {
  const TriMesh level = urn_level_set();
  const TopologyReport before = analyze(level);
  ASSERT_TRUE(before.closed() && before.consistently_oriented) << before.summary();
  expect_simplified_within(level, simplify_closed(level, 0.05), 0.05);
}

// A large surface goes in two halves side by side: the same guarantees, where they meet too.
TEST(SimplifyClosed, InTwoHalvesTheSameHolds) {
  const TriMesh level = urn_level_set();
  const TriMesh whole = simplify_closed(level, 0.05), halves = simplify_closed(level, 0.05, 0);
  expect_simplified_within(level, halves, 0.05);
  // The edges where the halves meet stay: a few more triangles than at once, not many.
  EXPECT_GT(halves.triangles.size(), whole.triangles.size());
  EXPECT_LT(static_cast<double>(halves.triangles.size()),
            1.5 * static_cast<double>(whole.triangles.size()));
}

struct Faults {
  std::size_t folded = 0, needles = 0;
};
Faults faults(const TriMesh& s, const Bvh& bvh) {
  std::size_t folded = 0, needles = 0;
  for (const auto& t : s.triangles) {
    const Vec3 &a = s.vertices[t[0]], &b = s.vertices[t[1]], &c = s.vertices[t[2]];
    const Vec3 n = normalized(cross(b - a, c - a));
    // The level set's outward direction at the centroid: towards the
    // centroid's nearest point from a point just inside it.
    const Vec3 centroid = (a + b + c) / 3;
    const Vec3 inside = centroid - n * 0.3, outside = centroid + n * 0.3;
    if (!is_inside(bvh, inside) || is_inside(bvh, outside)) {
      ++folded;
    }
    const double longest =
        std::max({squared_norm(b - a), squared_norm(c - b), squared_norm(a - c)});
    if (norm(cross(b - a, c - a)) < 0.05 * longest) {
      ++needles;
    }
  }
  return {folded, needles};
}

TEST(SimplifyClosed, NoTriangleFoldsOverOrBecomesANeedle) {
  const TriMesh level = urn_level_set();
  const TriMesh s = simplify_closed(level, 0.05);
  const Bvh bvh = build_bvh(level);
  const Faults in = faults(level, bvh), out = faults(s, bvh);
  EXPECT_EQ(out.folded, 0u);
  // The lattice has a few needles of its own (where the surface grazes a
  // voxel's corner); the collapses make none and remove some.
  EXPECT_LE(out.needles, in.needles);
}

TEST(SimplifyClosed, ZeroBoundOrOpenSurfaceIsReturnedAsIs) {
  const TriMesh sphere = testing::uv_sphere(20, 16, 32);
  EXPECT_EQ(simplify_closed(sphere, 0).triangles.size(), sphere.triangles.size());
  TriMesh open = sphere;
  open.triangles.pop_back();
  EXPECT_EQ(simplify_closed(open, 0.5).triangles.size(), open.triangles.size());
  EXPECT_LT(simplify_closed(sphere, 0.5).triangles.size(), sphere.triangles.size());
}

}  // namespace
}  // namespace sherd
