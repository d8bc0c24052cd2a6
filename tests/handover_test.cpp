#include "sherd/puzzle/handover.h"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

#include "sherd/mesh/measure.h"
#include "sherd/mesh/raycast.h"

namespace sherd {
namespace {

// Two fragments around +x and +y; their shared wall is the plane x = y. The
// pieces are built in a frame turned 45 degrees about z, where that wall is
// y' = 0 and fragment 0 lies on the side y' < 0.
const double kS = std::sqrt(0.5);
Vec3 world(const Vec3& p) { return {kS * (p.x - p.y), kS * (p.x + p.y), p.z}; }

std::vector<std::vector<Vec3>> outlines() {
  auto n = [](double x, double y, double z) { return normalized(Vec3{x, y, z}); };
  return {{n(1, -1, -1), n(1, 1, -1), n(1, 1, 1), n(1, -1, 1)},
          {n(1, 1, -1), n(-1, 1, -1), n(-1, 1, 1), n(1, 1, 1)}};
}

// An outward-oriented box [lo, hi] (in the turned frame), appended to m.
void add_box(TriMesh& m, Vec3 lo, Vec3 hi) {
  const auto base = static_cast<std::uint32_t>(m.vertices.size());
  for (int k = 0; k < 8; ++k)
    m.vertices.push_back(world({k & 1 ? hi.x : lo.x, k & 2 ? hi.y : lo.y, k & 4 ? hi.z : lo.z}));
  const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                           {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& q : quads) {
    m.triangles.push_back({base + q[0], base + q[1], base + q[2]});
    m.triangles.push_back({base + q[0], base + q[2], base + q[3]});
  }
}

// A hexahedron with corners c[k] in add_box's order (bit 0: x, bit 1: y, bit 2: z high), in
// world coordinates, appended to m (outward when x, y, z go that way).
void add_world_hex(TriMesh& m, const std::array<Vec3, 8>& c) {
  const auto base = static_cast<std::uint32_t>(m.vertices.size());
  for (const Vec3& p : c) m.vertices.push_back(p);
  const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                           {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& q : quads) {
    m.triangles.push_back({base + q[0], base + q[1], base + q[2]});
    m.triangles.push_back({base + q[0], base + q[2], base + q[3]});
  }
}

// A world box [lo, hi] whose x-low (x_low_on_wall) or x-high face is cut to the wall x = y.
std::array<Vec3, 8> world_bar(Vec3 lo, Vec3 hi, bool x_low_on_wall) {
  std::array<Vec3, 8> c;
  for (int k = 0; k < 8; ++k) {
    const double y = k & 2 ? hi.y : lo.y, z = k & 4 ? hi.z : lo.z;
    const bool high = k & 1;
    const double x = high == x_low_on_wall ? (high ? hi.x : lo.x) : y;
    c[k] = {x, y, z};
  }
  return c;
}

bool in_box(const Handover& h, const Vec3& p) {
  const double r = norm(p);
  return std::any_of(h.boxes.begin(), h.boxes.end(), [&](const HandoverBox& b) {
    return r >= b.r0 && r <= b.r1 && in_convex_cone(b.outline, p);
  });
}

TEST(Handover, ALoosePartOnTheWallGoesToTheNeighbourAndItsBoxHoldsNothingElse) {
  std::vector<TriMesh> pieces(2);
  add_box(pieces[0], {34, -44, -5}, {44, -34, 5});  // the main body, away from the wall
  add_box(pieces[0], {80, -8, -5}, {90, 0, 5});     // a loose part lying on the wall
  add_box(pieces[1], {80, 0, -5}, {90, 8, 5});      // the neighbour's material across it
  ASSERT_GT(signed_volume(pieces[0]), 0);
  std::vector<std::string> notes;
  const auto h = find_handovers(outlines(), pieces, 50, &notes);
  ASSERT_EQ(h.size(), 1u) << (notes.empty() ? "" : notes.front());
  EXPECT_EQ(h[0].from, 0);
  EXPECT_EQ(h[0].to, 1);
  EXPECT_NEAR(h[0].volume, 800, 1e-6);
  // The box holds the loose part and none of the main body.
  for (std::size_t v = 0; v < 8; ++v) EXPECT_FALSE(in_box(h[0], pieces[0].vertices[v]));
  for (std::size_t v = 8; v < 16; ++v) EXPECT_TRUE(in_box(h[0], pieces[0].vertices[v]));
  EXPECT_TRUE(in_box(h[0], world({85, -4, 0})));
  EXPECT_FALSE(in_box(h[0], world({39, -39, 0})));
}

// A magnet whose hole opens on the inner face at p (in the turned frame),
// along the ray from O.
Magnet magnet_at(const Vec3& p) {
  Magnet m;
  m.direction = normalized(world(p));
  m.piece_face_r = norm(p);
  m.hole_diameter = 6.2;
  return m;
}

TEST(Handover, AMagnetWhoseHoleOpensInTheLoosePartGoesWithIt) {
  std::vector<TriMesh> pieces(2);
  add_box(pieces[0], {34, -44, -5}, {44, -34, 5});
  add_box(pieces[0], {80, -8, -5}, {90, 0, 5});
  add_box(pieces[1], {80, 0, -5}, {90, 8, 5});
  const auto h = find_handovers(outlines(), pieces, 50);
  ASSERT_EQ(h.size(), 1u);
  EXPECT_TRUE(hands_over_magnet(h[0], magnet_at({80, -4, 0})));    // in the part
  EXPECT_FALSE(hands_over_magnet(h[0], magnet_at({34, -39, 0})));  // in the main body
  // Centre outside the part (1 mm below its floor), rim inside: cut in two by the box.
  EXPECT_TRUE(hands_over_magnet(h[0], magnet_at({80, -4, -6})));
  EXPECT_FALSE(hands_over_magnet(h[0], magnet_at({80, -4, -10})));  // rim clear of it too
}

TEST(Handover, APieceInOnePartOrAPartTouchingNoWallGivesNothing) {
  std::vector<TriMesh> pieces(2);
  add_box(pieces[0], {34, -44, -5}, {44, -34, 5});
  add_box(pieces[1], {80, 0, -5}, {90, 8, 5});
  EXPECT_TRUE(find_handovers(outlines(), pieces, 50).empty());
  add_box(pieces[0], {80, -12, -5}, {90, -4, 5});  // loose, but clear of the wall
  std::vector<std::string> notes;
  EXPECT_TRUE(find_handovers(outlines(), pieces, 50, &notes).empty());
  ASSERT_EQ(notes.size(), 1u);
  EXPECT_NE(notes[0].find("touches no neighbouring piece"), std::string::npos);
  // A donor that may not give keeps its part without a note.
  add_box(pieces[0], {80, -2, -5}, {90, 0, 5});  // now touching the wall (a separate box)
  notes.clear();
  EXPECT_TRUE(find_handovers(outlines(), pieces, 50, &notes, {false, true}).empty());
  EXPECT_TRUE(notes.empty());
}

TEST(Handover, APartThatMeetsOnlyTheNeighboursOwnLoosePartStays) {
  // Across the wall from piece 1's loose part lies piece 0's loose part, not
  // its main body: handing it over would leave piece 0 in two parts still.
  std::vector<TriMesh> pieces(2);
  add_box(pieces[0], {34, -44, -5}, {44, -34, 5});  // 0's main body
  add_box(pieces[0], {80, -8, -5}, {90, 0, 5});     // 0's loose part, on the wall
  add_box(pieces[1], {34, 34, -5}, {44, 50, 5});    // 1's main body, far from it
  add_box(pieces[1], {80, 0, -5}, {90, 4, 5});      // 1's loose part, across from 0's
  std::vector<std::string> notes;
  EXPECT_TRUE(find_handovers(outlines(), pieces, 50, &notes).empty());
  ASSERT_EQ(notes.size(), 2u);
  for (const auto& n : notes) EXPECT_NE(n.find("main body"), std::string::npos) << n;
  // With 1's body across the wall instead, 0's part goes to it.
  pieces[1] = {};
  add_box(pieces[1], {80, 0, -5}, {90, 20, 5});
  const auto h = find_handovers(outlines(), pieces, 50);
  ASSERT_EQ(h.size(), 1u);
  EXPECT_EQ(h[0].to, 1);
}

TEST(Handover, ABoxHoldsNoneOfTheBodyNearOAlongThePartsRays) {
  // World frame: fragment 0 is x >= |y|, its wall to fragment 1 the plane x = y. The loose
  // part is a bar at y 50-56 from the wall out to x = 155: its rays run from 45 degrees
  // (at 70 mm) round to 18 (at 163 mm). The main body lies at 66-91 mm on rays of the bar's
  // far end (y 22-42): 8 mm from the bar, outside the bar's bounding box grown by 5 mm. A
  // box over all the bar's rays from its least radius would take a corner of the body with
  // it, printed as a chip of the piece that receives the bar (man at 460 mm).
  std::vector<TriMesh> pieces(2);
  std::array<Vec3, 8> body;  // the main body, a plain box
  for (int k = 0; k < 8; ++k)
    body[k] = {k & 1 ? 85.0 : 62.0, k & 2 ? 42.0 : 22.0, k & 4 ? 12.0 : -12.0};
  add_world_hex(pieces[0], body);
  add_world_hex(pieces[0], world_bar({50, 50, -5}, {155, 56, 5}, true));  // the loose part
  add_world_hex(pieces[1], world_bar({44, 50, -5}, {56, 56, 5}, false));  // across the wall
  ASSERT_GT(signed_volume(pieces[0]), 0);
  ASSERT_GT(signed_volume(pieces[1]), 0);
  std::vector<std::string> notes;
  const auto h = find_handovers(outlines(), pieces, 50, &notes);
  ASSERT_EQ(h.size(), 1u) << (notes.empty() ? "" : notes.front());
  for (std::size_t v = 0; v < 8; ++v)
    EXPECT_FALSE(in_box(h[0], pieces[0].vertices[v])) << "body corner " << v;
  EXPECT_FALSE(in_box(h[0], {72, 38, 0}));
  for (std::size_t v = 8; v < 16; ++v)
    EXPECT_TRUE(in_box(h[0], pieces[0].vertices[v])) << "bar corner " << v;
  EXPECT_TRUE(in_box(h[0], {100, 53, 0}));  // the bar's middle
}

TEST(Handover, APartBesideTheMainBodyIsCutFromItByNarrowerBoxes) {
  std::vector<TriMesh> pieces(2);
  // The loose part is a wide thin plate on the wall; a corner of the (larger) main body
  // lies in its cone between its radii, 5 mm from it: one box cannot hold the plate
  // without that corner, columns of boxes can.
  add_box(pieces[0], {60, -35, -5}, {80, -25, 5});
  add_box(pieces[0], {85, -40, -5}, {88, 0, 5});
  add_box(pieces[1], {85, 0, -5}, {88, 8, 5});
  std::vector<std::string> notes;
  const auto h = find_handovers(outlines(), pieces, 50, &notes);
  ASSERT_EQ(h.size(), 1u) << (notes.empty() ? "" : notes.front());
  EXPECT_GT(h[0].boxes.size(), 1u);
  for (std::size_t v = 0; v < 8; ++v) EXPECT_FALSE(in_box(h[0], pieces[0].vertices[v]));
  for (std::size_t v = 8; v < 16; ++v) EXPECT_TRUE(in_box(h[0], pieces[0].vertices[v]));
  EXPECT_FALSE(in_box(h[0], world({80, -35, 5})));
  EXPECT_TRUE(in_box(h[0], world({86.5, -20, 0})));
}

// An outward-oriented prism over the counter-clockwise polygon `xy` (in the turned frame),
// its caps triangulated by `caps` (counter-clockwise index triples), from z0 to z1,
// appended to m as one closed part.
void add_prism(TriMesh& m, const std::vector<std::pair<double, double>>& xy,
               const std::vector<std::array<std::uint32_t, 3>>& caps, double z0, double z1) {
  const auto base = static_cast<std::uint32_t>(m.vertices.size());
  const auto n = static_cast<std::uint32_t>(xy.size());
  for (double z : {z0, z1})
    for (const auto& [x, y] : xy) m.vertices.push_back(world({x, y, z}));
  for (const auto& t : caps) {
    m.triangles.push_back({base + t[0], base + t[2], base + t[1]});              // bottom
    m.triangles.push_back({base + n + t[0], base + n + t[1], base + n + t[2]});  // top
  }
  for (std::uint32_t i = 0; i < n; ++i) {
    const std::uint32_t j = (i + 1) % n;
    m.triangles.push_back({base + i, base + j, base + n + j});
    m.triangles.push_back({base + i, base + n + j, base + n + i});
  }
}

// A main body with a U-shaped loose part around it, `gap` mm away on three sides: on the
// rays through the body the part lies both nearer O and farther than it, so no box can
// hold the part without some of the body.
std::vector<TriMesh> wrapped_body(double gap) {
  std::vector<TriMesh> pieces(2);
  add_box(pieces[0], {60, -55, -20}, {80, -25, 20});  // the main body
  const double a = 60 - gap, b = 80 + gap, y = -25 + gap;
  add_prism(
      pieces[0],
      {{a - 3, -40}, {a, -40}, {a, y}, {b, y}, {b, -40}, {b + 3, -40}, {b + 3, 0}, {a - 3, 0}},
      {{0, 1, 2}, {0, 2, 7}, {7, 2, 3}, {7, 3, 6}, {3, 4, 5}, {3, 5, 6}}, -5, 5);
  add_box(pieces[1], {a - 3, 0, -5}, {b + 3, 8, 5});  // the neighbour across the wall
  return pieces;
}

// A part wrapped `gap` mm around the body goes to the neighbour inside its own surface grown
// by kRegionGrowth, or a third of the gap when that is narrower (a leg pressed against the
// body): the region holds every point of the part with room and none of the body.
void expect_wrapped_part_in_its_region(double gap) {
  SCOPED_TRACE(fmt::format("gap {} mm", gap));
  std::vector<TriMesh> pieces = wrapped_body(gap);
  ASSERT_GT(signed_volume(pieces[0]), 0);
  std::vector<std::string> notes;
  const auto h = find_handovers(outlines(), pieces, 50, &notes);
  ASSERT_EQ(h.size(), 1u) << (notes.empty() ? "" : notes.front());
  EXPECT_EQ(h[0].to, 1);
  EXPECT_TRUE(h[0].boxes.empty());
  ASSERT_FALSE(h[0].region_mesh.triangles.empty());
  // Every face of the part moves out by the growth (half of it when a sharp edge needed less).
  const double growth = std::min(kRegionGrowth, gap / 3) / 2;
  const Bvh region = build_bvh(h[0].region_mesh);
  const double part_volume = h[0].volume;
  EXPECT_GT(signed_volume(h[0].region_mesh), part_volume);
  EXPECT_LT(signed_volume(h[0].region_mesh), part_volume * 1.01);
  for (std::size_t v = 8; v < pieces[0].vertices.size(); ++v) {
    EXPECT_TRUE(is_inside(region, pieces[0].vertices[v])) << v;
    EXPECT_GT(distance_to_surface(region, pieces[0].vertices[v]), growth) << v;
  }
  // Every point of the body's faces lies outside the region, clear of it.
  for (std::size_t v = 0; v < 8; ++v) {
    EXPECT_FALSE(is_inside(region, pieces[0].vertices[v]));
    EXPECT_GT(distance_to_surface(region, pieces[0].vertices[v]), gap / 3) << v;
  }
  for (const Vec3& p : {Vec3{60, -30, 0}, Vec3{80, -30, 0}, Vec3{70, -25, 0}, Vec3{70, -40, 0},
                        Vec3{60, -30, 4.9}, Vec3{80, -25, 0}}) {
    EXPECT_FALSE(is_inside(region, world(p)));
    EXPECT_GT(distance_to_surface(region, world(p)), gap / 3);
  }
  // A magnet on the part's face nearest O goes with it; one on the body's stays.
  EXPECT_TRUE(hands_over_magnet(h[0], magnet_at({60 - gap - 3, -20, 0})));
  EXPECT_FALSE(hands_over_magnet(h[0], magnet_at({60, -50, 0})));
}

TEST(Handover, APartWrappedCloseAroundTheBodyGoesInsideItsOwnGrownSurface) {
  expect_wrapped_part_in_its_region(0.3);
}

TEST(Handover, APartPressedAgainstTheBodyGoesInsideItsSurfaceGrownLessThanTheGap) {
  // A leg or an ear within a twentieth of a millimetre of the body (printed, still two parts).
  for (double gap : {0.05, 0.02, 0.008}) expect_wrapped_part_in_its_region(gap);
}

TEST(Handover, APartTooCloseToTheBodyToCutStaysWithANote) {
  for (double gap : {3 * kMinRegionGrowth * 0.8, 0.0}) {
    std::vector<TriMesh> pieces = wrapped_body(gap);
    std::vector<std::string> notes;
    EXPECT_TRUE(find_handovers(outlines(), pieces, 50, &notes).empty()) << gap;
    ASSERT_EQ(notes.size(), 1u) << gap;
    EXPECT_NE(notes[0].find("too close to cut it"), std::string::npos) << notes[0];
  }
}

TEST(Handover, AGrownPartHasEveryFaceMovedOutByTheGrowth) {
  TriMesh box;
  add_box(box, {10, -5, -5}, {20, 5, 5});
  const auto grown = grown_part(box, 0.1);
  ASSERT_TRUE(grown.has_value());
  EXPECT_GT(signed_volume(*grown), signed_volume(box));
  // A box's faces move out by 0.1 exactly: it is the box 0.2 larger each way.
  const Bvh g = build_bvh(*grown);
  for (const Vec3& v : box.vertices) {
    EXPECT_TRUE(is_inside(g, v));
    EXPECT_NEAR(distance_to_surface(g, v), 0.1, 1e-9);
  }
  EXPECT_NEAR(signed_volume(*grown), 10.2 * 10.2 * 10.2, 1e-6);
}

TEST(Handover, AGrownKnifeEdgeMovesItsTipFartherAndStillHoldsThePart) {
  // A wedge 20 mm deep whose faces meet at 5 degrees (a fracture wall grazing the surface):
  // every face moves out by the growth, so the tip moves 1 / sin(2.5 degrees) times it.
  const double half = 2.5 * std::numbers::pi / 180, h = 20 * std::tan(half);
  TriMesh wedge;
  add_prism(wedge, {{0, 0}, {20, -h}, {20, h}}, {{0, 1, 2}}, -5, 5);
  ASSERT_GT(signed_volume(wedge), 0);
  const auto grown = grown_part(wedge, 0.01);
  ASSERT_TRUE(grown.has_value());
  const Bvh g = build_bvh(*grown);
  for (const Vec3& v : wedge.vertices) {
    EXPECT_TRUE(is_inside(g, v));
    EXPECT_GE(distance_to_surface(g, v), 0.01 - 1e-9);
  }
  EXPECT_NEAR(distance(grown->vertices[0], wedge.vertices[0]),
              0.01 * std::sqrt(1 + 1 / std::pow(std::sin(half), 2)), 1e-6);
  // A knife edge sharper than kMaxLean allows is not grown.
  const double thin = 0.5 / kMaxLean;
  TriMesh needle;
  add_prism(needle, {{0, 0}, {20, -20 * thin}, {20, 20 * thin}}, {{0, 1, 2}}, -5, 5);
  EXPECT_FALSE(grown_part(needle, 0.01).has_value());
}

}  // namespace
}  // namespace sherd
