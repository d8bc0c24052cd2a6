#include "sherd/mesh/topology.h"

#include <gtest/gtest.h>

#include "mesh_fixtures.h"
#include "sherd/base/errors.h"
#include "sherd/mesh/weld.h"

namespace sherd {
namespace {

using test::cube;

TriMesh tetrahedron() {
  TriMesh m;
  m.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  m.triangles = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  return m;
}

TriMesh append(TriMesh a, const TriMesh& b) {
  auto base = static_cast<std::uint32_t>(a.vertices.size());
  a.vertices.insert(a.vertices.end(), b.vertices.begin(), b.vertices.end());
  for (auto t : b.triangles) a.triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
  return a;
}

TEST(Topology, CubeIsClosedOrientedAndOnePart) {
  TopologyReport r = analyze(cube());
  EXPECT_TRUE(r.closed());
  EXPECT_TRUE(r.consistently_oriented);
  EXPECT_EQ(r.components, 1u);
  EXPECT_EQ(r.triangles, 12u);
  EXPECT_EQ(r.vertices, 8u);
  EXPECT_NEAR(r.volume, 1.0, 1e-12);
  EXPECT_NO_THROW(require_closed(r, "cube"));
  EXPECT_NE(r.summary().find("closed"), std::string::npos);
}

TEST(Topology, TetrahedronVolumeIsOneSixth) {
  TopologyReport r = analyze(tetrahedron());
  EXPECT_TRUE(r.closed());
  EXPECT_TRUE(r.consistently_oriented);
  EXPECT_NEAR(r.volume, 1.0 / 6.0, 1e-12);
}

TEST(Topology, OpenBoxHasFourBoundaryEdges) {
  TriMesh m = cube();
  m.triangles.erase(m.triangles.begin() + 2, m.triangles.begin() + 4);  // remove the top face
  TopologyReport r = analyze(m);
  EXPECT_FALSE(r.closed());
  EXPECT_EQ(r.boundary_edges, 4u);
  EXPECT_EQ(r.non_manifold_edges, 0u);
  EXPECT_TRUE(r.consistently_oriented);
  ASSERT_FALSE(r.sample_bad_edges.empty());
  try {
    require_closed(r, "box.stl");
    FAIL() << "an open box passed";
  } catch (const GeometryError& e) {
    std::string msg = e.what();
    EXPECT_NE(msg.find("box.stl is not closed: 4 boundary edges, 0 non-manifold edges"),
              std::string::npos)
        << msg;
    EXPECT_EQ(msg.find('\n'), std::string::npos);
  }
}

TEST(Topology, TwoCubesAreTwoComponentsAndSplit) {
  TriMesh m = append(cube(), cube({3, 0, 0}, 2));
  TopologyReport r = analyze(m);
  EXPECT_EQ(r.components, 2u);
  EXPECT_TRUE(r.closed());
  EXPECT_NEAR(r.volume, 9.0, 1e-9);
  auto parts = split_components(m);
  ASSERT_EQ(parts.size(), 2u);
  EXPECT_EQ(parts[0].vertices.size(), 8u);
  EXPECT_NEAR(analyze(parts[0]).volume, 1.0, 1e-12);
  EXPECT_NEAR(analyze(parts[1]).volume, 8.0, 1e-12);
  EXPECT_TRUE(analyze(parts[1]).closed());
}

TEST(Topology, CubesTouchingAtAVertexSplitIntoClosedParts) {
  TriMesh m = weld(append(cube(), cube({1, 1, 1})));
  ASSERT_EQ(m.vertices.size(), 15u);
  auto parts = split_components(m);
  ASSERT_EQ(parts.size(), 2u);
  for (const auto& p : parts) {
    EXPECT_EQ(p.vertices.size(), 8u);
    EXPECT_TRUE(analyze(p).closed());
  }
}

TEST(Topology, FlippedFaceIsMisoriented) {
  TriMesh m = cube();
  std::swap(m.triangles[5][1], m.triangles[5][2]);
  TopologyReport r = analyze(m);
  EXPECT_TRUE(r.closed());
  EXPECT_FALSE(r.consistently_oriented);
  EXPECT_EQ(r.misoriented_edges, 3u);
  EXPECT_THROW(require_closed(r, "cube"), GeometryError);
}

TEST(Topology, InsideOutCubeIsOrientedWithNegativeVolume) {
  TriMesh m = cube();
  for (auto& t : m.triangles) std::swap(t[1], t[2]);
  TopologyReport r = analyze(m);
  EXPECT_TRUE(r.consistently_oriented);
  EXPECT_NEAR(r.volume, -1.0, 1e-12);
}

TEST(Topology, FinMakesNonManifoldEdge) {
  TriMesh m = cube();
  // A fin: one extra triangle hanging off the edge 0-1 of the closed cube.
  m.vertices.push_back({0.5, -1, -1});
  m.triangles.push_back({0, 1, 8});
  TopologyReport r = analyze(m);
  EXPECT_EQ(r.non_manifold_edges, 1u);
  EXPECT_EQ(r.boundary_edges, 2u);
  EXPECT_FALSE(r.closed());
  EXPECT_EQ(r.components, 1u);
  bool found = false;
  for (auto [a, b] : r.sample_bad_edges) found |= (a == 0 && b == 1);
  EXPECT_TRUE(found);
}

// Two cubes that share one edge: no boundary edge, but four faces on that edge. The
// summary says so, rather than calling the mesh open.
TEST(Topology, CubesSharingAnEdgeAreClosedButNotManifold) {
  const TriMesh m = weld(append(cube(), cube({1, 1, 0})));
  const TopologyReport r = analyze(m);
  EXPECT_EQ(r.boundary_edges, 0u);
  EXPECT_EQ(r.non_manifold_edges, 1u);
  EXPECT_FALSE(r.closed());
  EXPECT_NE(r.summary().find("closed but not manifold (1 non-manifold edges)"), std::string::npos)
      << r.summary();
  EXPECT_EQ(r.summary().find("open"), std::string::npos) << r.summary();
}

// A tetrahedron whose edge 0-1 has a T-junction at its midpoint 4, closed by a flat triangle
// (0, 1, 4): the sliver an engine's boolean leaves where a cut grazes a vertex.
TriMesh tetrahedron_with_a_flat_triangle() {
  TriMesh m = tetrahedron();
  m.vertices.push_back({0.5, 0, 0});
  m.triangles[1] = {0, 4, 3};  // (0, 1, 3) in two at the midpoint
  m.triangles.push_back({4, 1, 3});
  m.triangles.push_back({0, 1, 4});
  return m;
}

TEST(Topology, AFlatTriangleIsCountedAndMendedBySplittingItsNeighbour) {
  TriMesh m = tetrahedron_with_a_flat_triangle();
  const TopologyReport before = analyze(m);
  ASSERT_TRUE(before.closed());
  EXPECT_EQ(before.flat_triangles, 1u);
  EXPECT_NE(before.summary().find("1 zero-area triangle"), std::string::npos) << before.summary();

  EXPECT_EQ(mend_flat_triangles(m), 1u);
  const TopologyReport after = analyze(m);
  EXPECT_EQ(after.flat_triangles, 0u);
  EXPECT_TRUE(after.closed());
  EXPECT_TRUE(after.consistently_oriented);
  EXPECT_EQ(after.components, 1u);
  EXPECT_EQ(after.triangles, 6u);  // the flat one gone, the face across it in two
  EXPECT_NEAR(after.volume, 1.0 / 6, 1e-12);
  for (const auto& t : m.triangles) EXPECT_FALSE(is_flat(m, t));
  EXPECT_EQ(mend_flat_triangles(m), 0u);  // nothing left to mend
}

TEST(Topology, ASplitHalfThatIsAFaceTheOtherWayRoundGoesWithIt) {
  // The tetrahedron's face (0, 1, 3) poked at 4, on the line from 0 through 1 beyond 1: a fold
  // around 4 whose flat face (1, 4, 0) has 1 in the middle (the chinese dragon's core had one).
  TriMesh m = tetrahedron();
  m.vertices.push_back({2, 0, 0});
  m.triangles[1] = {1, 4, 0};
  m.triangles.push_back({1, 3, 4});
  m.triangles.push_back({3, 0, 4});
  ASSERT_TRUE(analyze(m).closed());
  ASSERT_EQ(analyze(m).flat_triangles, 1u);
  EXPECT_EQ(mend_flat_triangles(m), 1u);
  const TopologyReport after = analyze(m);
  EXPECT_TRUE(after.closed());
  EXPECT_TRUE(after.consistently_oriented);
  EXPECT_EQ(after.flat_triangles, 0u);
  EXPECT_EQ(after.triangles, 4u);  // the tetrahedron again
  EXPECT_NEAR(after.volume, 1.0 / 6, 1e-12);
  for (const auto& t : m.triangles)
    for (auto v : t) EXPECT_NE(v, 4u);
}

TEST(Topology, AFlatTriangleOnAnOpenEdgeIsKept) {
  TriMesh m = tetrahedron_with_a_flat_triangle();
  m.triangles.erase(m.triangles.begin());  // (0, 2, 1): the face across the flat one's long edge
  EXPECT_EQ(mend_flat_triangles(m), 0u);
  EXPECT_EQ(analyze(m).flat_triangles, 1u);
  EXPECT_EQ(m.triangles.size(), 5u);
}

TEST(Topology, UnweldedCubeIsOpen) {
  TriMesh soup;
  TriMesh c = cube();
  for (auto t : c.triangles) {
    auto base = static_cast<std::uint32_t>(soup.vertices.size());
    for (auto i : t) soup.vertices.push_back(c.vertices[i]);
    soup.triangles.push_back({base, base + 1, base + 2});
  }
  EXPECT_EQ(analyze(soup).components, 12u);
  EXPECT_EQ(analyze(soup).boundary_edges, 36u);
  EXPECT_TRUE(analyze(weld(soup)).closed());
}

}  // namespace
}  // namespace sherd
