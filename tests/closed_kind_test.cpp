#include "sherd/shell/closed_kind.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <utility>
#include <vector>

#include "shell_fixtures.h"
#include "sherd/mesh/append.h"
#include "sherd/mesh/measure.h"
#include "sherd/mesh/urn.h"
#include "sherd/mesh/winding.h"
#include "sherd/shell/shell.h"
#include "sherd/shell/thin_vessel.h"

namespace sherd {
namespace {

using testing::star_prism;
using testing::uv_sphere;

// A closed cylinder about z from z0 to z1, outward, `nu` sides.
TriMesh rod(double r, double z0, double z1, int nu = 24, double x = 0) {
  std::vector<std::pair<double, double>> outline;
  for (int i = 0; i < nu; ++i) {
    const double u = 2 * std::numbers::pi * i / nu;
    outline.push_back({x + r * std::cos(u), r * std::sin(u)});
  }
  return star_prism(outline, {x, 0}, z0, z1);
}

// The part with its faces outward.
TriMesh outward(TriMesh m) {
  if (signed_volume(m) < 0)
    for (auto& t : m.triangles) std::swap(t[1], t[2]);
  return m;
}

void shift(TriMesh& m, Vec3 d) {
  for (auto& p : m.vertices) p += d;
}

// A cup about z modelled as one closed surface (the paper's pot, low-poly): the outer wall and
// its base, the rim, the inner wall and the floor `wall` mm in; 200 mm tall, O at its box
// centre (in the cup's inside, 100 mm below the mouth).
TriMesh thick_cup(double wall, int nu = 12) {
  const double r0 = 60, r1 = 72, z0 = -100, z1 = 100;
  TriMesh m;
  auto ring = [&](double r, double z) {
    for (int i = 0; i < nu; ++i) {
      const double u = 2 * std::numbers::pi * i / nu;
      m.vertices.push_back({r * std::cos(u), r * std::sin(u), z});
    }
    return static_cast<std::uint32_t>(m.vertices.size() - nu);
  };
  auto band = [&](std::uint32_t a, std::uint32_t b) {  // quads from ring a to ring b
    for (int i = 0; i < nu; ++i) {
      const auto j = static_cast<std::uint32_t>((i + 1) % nu), k = static_cast<std::uint32_t>(i);
      m.triangles.push_back({a + k, a + j, b + j});
      m.triangles.push_back({a + k, b + j, b + k});
    }
  };
  auto fan = [&](std::uint32_t a, double z, bool up) {
    m.vertices.push_back({0, 0, z});
    const auto c = static_cast<std::uint32_t>(m.vertices.size() - 1);
    for (int i = 0; i < nu; ++i) {
      const auto j = static_cast<std::uint32_t>((i + 1) % nu), k = static_cast<std::uint32_t>(i);
      if (up)
        m.triangles.push_back({c, a + k, a + j});
      else
        m.triangles.push_back({c, a + j, a + k});
    }
  };
  const std::uint32_t ob = ring(r0, z0), ot = ring(r1, z1);
  const std::uint32_t it = ring(r1 - wall, z1), ib = ring(r0 - wall, z0 + wall);
  band(ob, ot);  // the outer wall, facing out
  band(ot, it);  // the rim
  band(it, ib);  // the inner wall, facing the axis
  fan(ob, z0, false);
  fan(ib, z0 + wall, true);  // the floor, facing up into the cup
  return m;
}

// A scarecrow of 4 closed parts that overlap, 300 mm tall, O at its box centre: a pole
// through a coat with its arms out (a prism 26 mm deep), a head on the pole, a hat on the head.
TriMesh scarecrow() {
  TriMesh m = outward(rod(9, -150, 112));
  TriMesh coat = star_prism(
      {{-32, -40}, {32, -40}, {32, 50}, {115, 50}, {115, 75}, {-115, 75}, {-115, 50}, {-32, 50}},
      {0, 62}, -13, 13);
  for (auto& p : coat.vertices) p = Vec3{p.x, -p.z, p.y};  // the outline in the xz plane
  for (auto& t : coat.triangles) std::swap(t[1], t[2]);    // the swap of y and z mirrored it
  append_part(m, outward(coat));
  append_part(m, outward(uv_sphere(24, 10, 16, {0, 0, 102})));
  append_part(m, outward(rod(34, 118, 124)));  // a hat's brim on the head
  return m;
}

TEST(ClosedKind, OverlappingPartsAreASolidNotAShell) {
  const TriMesh figure = scarecrow();
  ASSERT_GT(signed_volume(figure), 0);
  ASSERT_LT(2 * signed_volume(figure) / surface_area(figure), 15) << "a mean wall like a shell's";
  const ClosedKind kind = classify_closed(figure);
  EXPECT_FALSE(kind.vessel) << "O in the pole and the coat (winding " << kind.winding << ")";
  EXPECT_GE(kind.winding, 1.5) << "two parts overlap at O";
  EXPECT_FALSE(cavity_core_surfaces(figure, 0.5, 1.0)) << "an overlap is no cavity";
  EXPECT_FALSE(thin_vessel_outer_wall(figure, 9, 15)) << "O in the material";
  // O beside the pole, under an arm: outside every part, but open all round.
  TriMesh beside = figure;
  shift(beside, {-60, 0, -30});
  EXPECT_FALSE(classify_closed(beside).vessel);
  EXPECT_FALSE(thin_vessel_outer_wall(beside, 9, 15));
}

TEST(ClosedKind, ASlimCylinderIsASolid) {
  const TriMesh slim = rod(15, -150, 150, 48);  // 2V/A about 14 mm: a shell's mean wall
  const ClosedKind kind = classify_closed(slim);
  EXPECT_FALSE(kind.vessel);
  EXPECT_FALSE(kind.moved);
}

TEST(ClosedKind, AThickCupIsAVesselWithOInItsCavity) {
  const TriMesh cup = thick_cup(22);
  ASSERT_GT(signed_volume(cup), 0);
  const ClosedKind at_centre = classify_closed(cup);
  EXPECT_TRUE(at_centre.vessel);
  EXPECT_FALSE(at_centre.moved);
  EXPECT_LT(at_centre.winding, 0.5);
  // Its outer wall is the shell's outside, the handle-less cup's inside dropped.
  auto outer = thin_vessel_outer_wall(cup, std::numeric_limits<double>::infinity(), 15, 0, 15);
  ASSERT_TRUE(outer);
  EXPECT_GT(outer->wall, 15);
  EXPECT_LT(outer->outer_faces, cup.triangles.size());
  // The box centre in the wall (a handle widens the box): O moves into the cavity, near the
  // cup's axis, far from the wall.
  TriMesh off = cup;
  shift(off, {-55, 0, 0});
  const ClosedKind in_wall = classify_closed(off, true, 10);
  ASSERT_TRUE(in_wall.vessel);
  EXPECT_TRUE(in_wall.moved);
  const Vec3 axis = in_wall.cavity - Vec3{-55, 0, 0};
  EXPECT_LT(std::hypot(axis.x, axis.y), 10) << "O on the cup's axis";
  EXPECT_LT(WindingNumber(off)(in_wall.cavity), 0.5);
  EXPECT_GE(in_wall.enclosure, kMovedCavityEnclosure);
  EXPECT_FALSE(classify_closed(off, false).vessel) << "no search: O stays in the wall";
}

TEST(ClosedKind, TheUrnIsAVesselKeptAsItsShell) {
  UrnProfile profile = read_urn_profile(SHERD_SOURCE_DIR "/examples/saltdean-urn/profile.json");
  TriMesh urn = make_urn(profile, 20000, UrnSurface::Solid);
  shift(urn, -bounding_box(urn).centre());
  const ClosedKind kind = classify_closed(urn);
  EXPECT_TRUE(kind.vessel);
  EXPECT_FALSE(kind.moved);
  // Its 10 mm wall is under 1.5 t: not taken to its outer wall as a thick vessel.
  EXPECT_FALSE(thin_vessel_outer_wall(urn, std::numeric_limits<double>::infinity(), 15, 0, 15));
  EXPECT_TRUE(cavity_core_surfaces(urn, 0.5, 1.5));
}

}  // namespace
}  // namespace sherd
