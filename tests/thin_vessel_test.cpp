#include "sherd/shell/thin_vessel.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "shell_fixtures.h"
#include "sherd/mesh/append.h"
#include "sherd/mesh/measure.h"
#include "sherd/mesh/raycast.h"
#include "sherd/mesh/topology.h"
#include "sherd/mesh/urn.h"
#include "sherd/shell/shell.h"

namespace sherd {
namespace {

using testing::sphere_directions;
using testing::uv_sphere;

// A closed ring handle (a torus around the y axis through `centre`), outward.
TriMesh torus(Vec3 centre, double big, double small, int nu = 48, int nv = 16) {
  TriMesh m;
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      const double u = 2 * std::numbers::pi * i / nu, v = 2 * std::numbers::pi * j / nv;
      const double r = big + small * std::cos(v);
      m.vertices.push_back(centre + Vec3{r * std::cos(u), small * std::sin(v), r * std::sin(u)});
    }
  auto at = [&](int i, int j) { return static_cast<std::uint32_t>((i % nu) * nv + j % nv); };
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      m.triangles.push_back({at(i, j), at(i, j + 1), at(i + 1, j + 1)});
      m.triangles.push_back({at(i, j), at(i + 1, j + 1), at(i + 1, j)});
    }
  if (signed_volume(m) < 0)
    for (auto& t : m.triangles) std::swap(t[1], t[2]);
  return m;
}

struct Vessel {
  TriMesh two_walled;  // the closed urn with its inner face, O at the box centre
  TriMesh outer_wall;  // its outer wall alone, open at the mouth, in the same frame
};

Vessel urn_with_wall(double wall) {
  UrnProfile profile = read_urn_profile(SHERD_SOURCE_DIR "/examples/saltdean-urn/profile.json");
  profile.wall_thickness = wall;
  Vessel v{make_urn(profile, 20000, UrnSurface::Solid),
           make_urn(profile, 20000, UrnSurface::Outer)};
  const Vec3 centre = bounding_box(v.two_walled).centre();
  for (auto& p : v.two_walled.vertices) p -= centre;
  for (auto& p : v.outer_wall.vertices) p -= centre;
  return v;
}

// A 6 mm wall (a pot's, at 300 mm), thinner than the 10 mm shell: the vessel's outer wall, open
// at its mouth, solidifies into a shell at least t thick everywhere along the rays from O, whose
// outer face is the outer wall within a voxel; the mouth stays open.
TEST(ThinVessel, SixMillimetreWallSolidifiesTenMillimetresInFromTheOuterWall) {
  const double t = 10;
  Vessel urn = urn_with_wall(6);
  auto vessel = thin_vessel_outer_wall(urn.two_walled, 0.9 * t, 1.5 * t);
  ASSERT_TRUE(vessel) << "a 6 mm wall is too thin for a 10 mm shell";
  EXPECT_NEAR(vessel->wall, 6, 0.6);
  EXPECT_EQ(vessel->other_parts, 0u);
  EXPECT_EQ(boundary_loops(vessel->outer).size(), 1u) << "open at the mouth only";

  ShellOptions opt;
  opt.thickness = t;
  opt.voxel = 1.5;  // coarser than the build's 1 mm, for a quick test
  ShellSurfaces s = make_shell_surfaces(vessel->outer, opt);
  ASSERT_TRUE(s.mouth) << "the mouth stays open";
  const Bvh wall = build_bvh(urn.outer_wall), inner = build_bvh(s.inner);
  const double tol = s.voxel;
  // The outer face is the vessel's outer wall (and the rim), not the dropped inner face.
  const Bvh outer_face = build_bvh(s.outer);
  for (const Vec3& p : urn.outer_wall.vertices)
    ASSERT_LT(distance_to_surface(outer_face, p), tol) << "the outer wall moved";
  for (const Vec3& p : vessel->outer.vertices) ASSERT_LT(distance_to_surface(wall, p), 6.5);
  int measured = 0;
  double thinnest = 1e9;
  for (const Vec3& d : sphere_directions(2000)) {
    const double hit = first_hit(inner, Vec3{}, d);
    if (!std::isfinite(hit)) continue;
    const Vec3 p = d * hit;
    if (dot(p - s.mouth->centre, s.mouth->normal) > -tol) continue;  // through the mouth
    thinnest = std::min(thinnest, distance_to_surface(wall, p));
    ++measured;
  }
  EXPECT_GT(measured, 1000);
  EXPECT_GE(thinnest, t - tol) << "the shell is thinner than shell.thickness somewhere";
  EXPECT_LT(thinnest, t + tol) << "the shell is thicker than shell.thickness all over";
}

// Handles modelled as separate closed shells stay with the outer wall, whole, for the solid
// to be their union; a wall as thick as the shell (the bundled urn's) is not a thin vessel,
// and neither is a solid ball (O in the material).
TEST(ThinVessel, HandlesStayWholeAndThickWallsOrSolidsAreNone) {
  Vessel urn = urn_with_wall(3);
  TriMesh with_handles = urn.two_walled;
  const double mid = bounding_box(urn.two_walled).centre().z + 26;
  append_part(with_handles, torus({180, 0, mid}, 36, 7));
  append_part(with_handles, torus({-180, 0, mid}, 36, 7));
  auto vessel = thin_vessel_outer_wall(with_handles, 9, 15);
  ASSERT_TRUE(vessel);
  EXPECT_EQ(vessel->other_parts, 2u);
  EXPECT_GT(bounding_box(vessel->outer).size().x, bounding_box(urn.two_walled).size().x + 100)
      << "the handles were dropped";
  EXPECT_EQ(split_components(vessel->outer).size(), 3u);

  EXPECT_FALSE(thin_vessel_outer_wall(urn_with_wall(10).two_walled, 9, 15))
      << "the bundled urn's 10 mm wall is kept as the shell";
  EXPECT_FALSE(thin_vessel_outer_wall(uv_sphere(50, 24, 48), 9, 15)) << "O in the material";
}

}  // namespace
}  // namespace sherd
