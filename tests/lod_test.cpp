#include "sherd/shell/lod.h"

#include <gtest/gtest.h>

#include "shell_fixtures.h"
#include "sherd/mesh/measure.h"
#include "sherd/mesh/topology.h"
#include "sherd/mesh/urn.h"
#include "sherd/shell/shell.h"

namespace sherd {
namespace {

TEST(Lod, ClosedSphereStaysClosedNearTheTarget) {
  TriMesh s = testing::uv_sphere(50, 64, 128);
  TriMesh p = simplify(s, 800);
  TopologyReport r = analyze(p);
  EXPECT_TRUE(r.closed()) << r.summary();
  EXPECT_TRUE(r.consistently_oriented) << r.summary();
  EXPECT_LE(p.triangles.size(), 800u);
  EXPECT_GE(p.triangles.size(), 600u);
  EXPECT_NEAR(signed_volume(p), signed_volume(s), 0.03 * signed_volume(s));
}

TEST(Lod, OpenUrnKeepsItsRim) {
  UrnProfile profile = read_urn_profile(SHERD_SOURCE_DIR "/examples/saltdean-urn/profile.json");
  TriMesh s = testing::urn_outer_surface(profile, 64, 6);
  TriMesh p = simplify(s, 800);
  EXPECT_LT(p.triangles.size(), s.triangles.size() / 4);
  auto before = boundary_loops(s), after = boundary_loops(p);
  ASSERT_EQ(after.size(), 1u);
  EXPECT_EQ(after[0].size(), before[0].size());
  EXPECT_EQ(analyze(p).non_manifold_edges, 0u);
}

TEST(Lod, SmallMeshIsReturnedAsIs) {
  TriMesh s = testing::uv_sphere(10, 8, 16);
  EXPECT_EQ(simplify(s, 800).triangles.size(), s.triangles.size());
}

}  // namespace
}  // namespace sherd
