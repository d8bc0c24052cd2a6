#include "sherd/shell/thin_vessel.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <utility>
#include <vector>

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

// A surface of revolution about z through (r, z) points from the bottom up, its bottom closed
// at r = 0, facing away from the axis (towards it when `inward`).
TriMesh lathe(const std::vector<std::pair<double, double>>& rz, int nu, bool inward) {
  TriMesh m;
  for (auto [r, z] : rz)
    for (int i = 0; i < nu; ++i) {
      const double u = 2 * std::numbers::pi * i / nu;
      m.vertices.push_back({r * std::cos(u), r * std::sin(u), z});
    }
  auto at = [&](std::size_t k, int i) { return static_cast<std::uint32_t>(k * nu + i % nu); };
  for (std::size_t k = 0; k + 1 < rz.size(); ++k)
    for (int i = 0; i < nu; ++i) {
      m.triangles.push_back({at(k, i), at(k, i + 1), at(k + 1, i + 1)});
      m.triangles.push_back({at(k, i), at(k + 1, i + 1), at(k + 1, i)});
    }
  const auto c = static_cast<std::uint32_t>(m.vertices.size());
  m.vertices.push_back({0, 0, rz.front().second});
  for (int i = 0; i < nu; ++i) m.triangles.push_back({c, at(0, i + 1), at(0, i)});
  if (inward)
    for (auto& t : m.triangles) std::swap(t[1], t[2]);
  return m;
}

// A closed cylinder about z (a lid, a plug), outward.
TriMesh cylinder(double r, double z0, double z1, int nu = 48) {
  TriMesh m = lathe({{r, z0}, {r, z1}}, nu, false);
  const auto c = static_cast<std::uint32_t>(m.vertices.size());
  m.vertices.push_back({0, 0, z1});
  for (int i = 0; i < nu; ++i)
    m.triangles.push_back(
        {c, static_cast<std::uint32_t>(nu + i), static_cast<std::uint32_t>(nu + (i + 1) % nu)});
  return m;
}

// The profile of a jar 300 mm tall around O at mid-height, its outer wall radius at z.
double jar_radius(double z) { return 100 + 20 * std::sin(std::numbers::pi * (z + 150) / 300); }

// A jar's wall as two open sheets `wall` mm apart (not joined at the rim), O inside.
std::pair<TriMesh, TriMesh> jar_sheets(double wall, int nu = 64, int nz = 40) {
  std::vector<std::pair<double, double>> outer, inner;
  for (int k = 0; k <= nz; ++k) {
    const double z = -150 + 300.0 * k / nz;
    outer.push_back({jar_radius(z), z});
    if (z >= -150 + wall) inner.push_back({jar_radius(z) - wall, z});
  }
  inner.front().second = -150 + wall;
  return {lathe(outer, nu, false), lathe(inner, nu, true)};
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

// A jar scanned inside and out whose two faces are open sheets 4 mm apart (not joined at the
// rim), with two handles through its wall, a lid sunk in its mouth and a lid on a second one:
// the outer sheet is the outer wall, the inner sheet dropped, the handles kept whole, the sunk
// lid dropped as inside the vessel; solidified, the shell is shell.thickness along the rays
// from O and the mouth stays open.
TEST(ThinVessel, AnOpenTwoSheetWallKeepsItsOuterSheetAndItsPartsOutside) {
  const double t = 10;
  auto [outer, inner] = jar_sheets(4);
  TriMesh jar = inner;  // the inner sheet first: which sheet is outside is not the order
  append_part(jar, outer);
  append_part(jar, torus({jar_radius(50) + 20, 0, 50}, 30, 7));
  append_part(jar, torus({-jar_radius(50) - 20, 0, 50}, 30, 7));
  append_part(jar, cylinder(jar_radius(150) - 6, 125, 150));  // a lid sunk level with the rim
  auto vessel = thin_vessel_outer_wall(jar, 0.9 * t, 1.5 * t);
  ASSERT_TRUE(vessel) << "a 4 mm wall in two sheets is a thin vessel";
  EXPECT_TRUE(vessel->open_sheets);
  EXPECT_NEAR(vessel->wall, 4, 0.5);
  EXPECT_EQ(vessel->other_parts, 2u) << "the handles";
  EXPECT_EQ(vessel->inside_parts, 1u) << "the lid sunk in the mouth";
  EXPECT_EQ(vessel->outer_faces, outer.triangles.size());
  const Bvh outer_bvh = build_bvh(outer);
  std::vector<TriMesh> kept = split_components(vessel->outer);
  ASSERT_EQ(kept.size(), 3u);
  std::size_t on_outer = 0;
  for (const TriMesh& part : kept)
    if (std::all_of(part.vertices.begin(), part.vertices.end(),
                    [&](const Vec3& p) { return distance_to_surface(outer_bvh, p) < 1e-6; }))
      ++on_outer;
  EXPECT_EQ(on_outer, 1u) << "the vessel kept is not the outer sheet";
  EXPECT_GT(bounding_box(vessel->outer).size().x, bounding_box(outer).size().x + 60)
      << "the handles were dropped";

  TriMesh lid_on = inner;
  append_part(lid_on, outer);
  append_part(lid_on, cylinder(jar_radius(150) + 4, 150, 158));  // a lid resting on the rim
  auto covered = thin_vessel_outer_wall(lid_on, 0.9 * t, 1.5 * t);
  ASSERT_TRUE(covered);
  EXPECT_EQ(covered->other_parts, 1u) << "a lid on the rim is kept";
  EXPECT_EQ(covered->inside_parts, 0u);
  EXPECT_EQ(covered->apart_parts, 0u);

  TriMesh lifted = inner;  // a lid modelled 2 mm off the rim, a knob on it: a loose solid
  append_part(lifted, outer);
  append_part(lifted, cylinder(jar_radius(150) + 4, 152, 160));
  append_part(lifted, cylinder(14, 160, 176, 16));
  append_part(lifted, torus({jar_radius(50) + 20, 0, 50}, 30, 7));
  auto off = thin_vessel_outer_wall(lifted, 0.9 * t, 1.5 * t);
  ASSERT_TRUE(off);
  EXPECT_EQ(off->apart_parts, 2u) << "the lid off the rim and its knob";
  EXPECT_EQ(off->other_parts, 1u) << "the handle";
  EXPECT_EQ(split_components(off->outer).size(), 2u);
  auto bridged = thin_vessel_outer_wall(lifted, 0.9 * t, 1.5 * t, 3);
  ASSERT_TRUE(bridged);
  EXPECT_EQ(bridged->apart_parts, 0u) << "a gap of 2 mm is under the 3 mm asked";

  ShellOptions opt;
  opt.thickness = t;
  opt.voxel = 1.5;
  auto plain = thin_vessel_outer_wall(
      [&] {
        TriMesh m = outer;
        append_part(m, inner);
        return m;
      }(),
      0.9 * t, 1.5 * t);
  ASSERT_TRUE(plain);
  ShellSurfaces s = make_shell_surfaces(plain->outer, opt);
  ASSERT_TRUE(s.mouth) << "the mouth stays open";
  const Bvh inner_face = build_bvh(s.inner);
  int measured = 0;
  double thinnest = 1e9;
  for (const Vec3& d : sphere_directions(2000)) {
    const double hit = first_hit(inner_face, Vec3{}, d);
    if (!std::isfinite(hit)) continue;
    const Vec3 p = d * hit;
    if (dot(p - s.mouth->centre, s.mouth->normal) > -s.voxel) continue;  // through the mouth
    thinnest = std::min(thinnest, distance_to_surface(outer_bvh, p));
    ++measured;
  }
  EXPECT_GT(measured, 1000);
  EXPECT_GE(thinnest, t - s.voxel) << "the shell is thinner than shell.thickness somewhere";
  EXPECT_LT(thinnest, t + s.voxel) << "the shell was built from the inner sheet";

  EXPECT_FALSE(thin_vessel_outer_wall(outer, 0.9 * t, 1.5 * t)) << "one open sheet: a scan";
  auto [far_outer, far_inner] = jar_sheets(12);
  TriMesh thick = far_outer;
  append_part(thick, far_inner);
  EXPECT_FALSE(thin_vessel_outer_wall(thick, 0.9 * t, 1.5 * t)) << "a 12 mm wall is no thin one";
}

// A closed thin vessel with a collar around its shoulder, one surface: the collar's underside
// looks towards O but O cannot see it behind the wall, so it stays in the outer wall (as a
// handle fused to the body keeps its side facing the body), and only the inner face goes.
TEST(ThinVessel, FacesHiddenFromOBehindTheWallStayInTheOuterWall) {
  const double wall = 4;
  std::vector<std::pair<double, double>> out_rz, in_rz;
  for (int k = 0; k <= 30; ++k)
    if (const double z = -150 + 10.0 * k; z < 40 || z > 54) out_rz.push_back({110, z});
  // A collar 30 mm wide at z 40 .. 54 (its underside looks down, towards O).
  out_rz.insert(out_rz.end(), {{110, 40}, {140, 42}, {140, 52}, {110, 54}});
  std::sort(out_rz.begin(), out_rz.end(), [](auto a, auto b) { return a.second < b.second; });
  for (int k = 0; k <= 30; ++k) in_rz.push_back({110 - wall, -150 + wall + (300 - wall) * k / 30});
  TriMesh outer = lathe(out_rz, 64, false), inner = lathe(in_rz, 64, true);
  // One closed surface: the rim joins the two top rings.
  TriMesh jar = outer;
  const auto n = static_cast<std::uint32_t>(outer.vertices.size());
  append_part(jar, inner);
  const auto top_out = static_cast<std::uint32_t>((out_rz.size() - 1) * 64);
  const auto top_in = n + static_cast<std::uint32_t>((in_rz.size() - 1) * 64);
  for (std::uint32_t i = 0; i < 64; ++i) {
    const std::uint32_t j = (i + 1) % 64;
    jar.triangles.push_back({top_out + i, top_out + j, top_in + j});
    jar.triangles.push_back({top_out + i, top_in + j, top_in + i});
  }
  ASSERT_TRUE(boundary_loops(jar).empty());
  ASSERT_GT(signed_volume(jar), 0);
  auto vessel = thin_vessel_outer_wall(jar, 9, 15);
  ASSERT_TRUE(vessel);
  EXPECT_FALSE(vessel->open_sheets);
  EXPECT_EQ(boundary_loops(vessel->outer).size(), 1u) << "open at the mouth only";
  EXPECT_EQ(vessel->outer_faces, outer.triangles.size() + 2 * 64)
      << "the outer wall and the rim, the collar's underside with them";
  const double rim = 32 * std::sin(2 * std::numbers::pi / 64) *
                     (110 * 110 - (110 - wall) * (110 - wall));  // a 64-gon's annulus
  EXPECT_NEAR(surface_area(vessel->outer), surface_area(outer) + rim, 1e-6 * surface_area(outer));

  TriMesh holed = jar;  // a scan's hole in the body: still one vessel of both faces
  holed.triangles.erase(holed.triangles.begin() + 64 * 10, holed.triangles.begin() + 64 * 10 + 6);
  auto scanned = thin_vessel_outer_wall(holed, 9, 15);
  ASSERT_TRUE(scanned) << "a hole in the wall";
  EXPECT_FALSE(scanned->open_sheets);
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
