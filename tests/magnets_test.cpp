#include "sherd/puzzle/magnets.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>

#include "magnet_fixtures.h"
#include "sherd/base/errors.h"
#include "sherd/fracture/spherical_polygon.h"
#include "sherd/mesh/raycast.h"
#include "sherd/verify/magnet_check.h"
#include "temp_dir.h"

namespace sherd {
namespace {

using testing::ragged_fragment;
using testing::sphere;
using testing::sphere_shell;

class SphereShell : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    shell_ = new Bvh(build_bvh(sphere_shell(100, 110)));
    core_ = new Bvh(build_bvh(sphere(99.5)));
  }
  static void TearDownTestSuite() {
    delete shell_;
    delete core_;
  }
  static Bvh* shell_;
  static Bvh* core_;
};
Bvh* SphereShell::shell_ = nullptr;
Bvh* SphereShell::core_ = nullptr;

//! The hole rim at the inner face stays inside the outline, edge_margin + kerf/2 from every wall.
void expect_inside_with_margin(const std::vector<Vec3>& outline, const Magnet& m,
                               const MagnetOptions& opt, double kerf) {
  PolygonLocator loc(outline);
  for (const Vec3& p : hole_prism_points(piece_hole(m, opt), opt.sides)) {
    const Vec3 q = normalized(p);
    EXPECT_TRUE(loc.contains(q));
    EXPECT_GE(distance_to_walls(outline, normalized(p) * (m.piece_face_r - 0.2)),
              opt.edge_margin + kerf / 2 - 0.05);
  }
}

TEST(MagnetRule, MoreMagnetsForLargerFacesUpToKMax) {
  MagnetOptions opt;
  EXPECT_EQ(magnets_for_area(100, opt), 1);
  EXPECT_EQ(magnets_for_area(2600, opt), 2);
  EXPECT_EQ(magnets_for_area(6000, opt), 3);
  EXPECT_EQ(magnets_for_area(1e6, opt), 4);
  opt.k_min = 2;
  EXPECT_EQ(magnets_for_area(0, opt), 2);
}

TEST_F(SphereShell, RaggedFragmentGetsSpreadHolesInsideWithMargin) {
  const auto outline = ragged_fragment({1, 0.2, 0.3}, 0.45);
  MagnetOptions opt;
  const double kerf = 0.4;
  MagnetPlacement p = place_magnets(outline, *shell_, nullptr, opt, kerf);
  EXPECT_TRUE(p.problems.empty()) << p.problems.front();
  EXPECT_EQ(p.planned, magnets_for_area(p.inner_area, opt));
  EXPECT_GE(p.planned, 2);
  ASSERT_EQ(static_cast<int>(p.magnets.size()), p.planned);
  for (const Magnet& m : p.magnets) {
    EXPECT_NEAR(m.piece_face_r, 100, 0.1);
    EXPECT_NEAR(m.core_face_r, m.piece_face_r - opt.clearance, 1e-9);
    EXPECT_NEAR(m.hole_diameter, 6.2, 1e-12);
    EXPECT_GE(m.hole_depth, 4.3 - 1e-9);
    EXPECT_LE(m.hole_depth, 4.5);
    EXPECT_GE(m.skin, opt.skin);
    expect_inside_with_margin(outline, m, opt, kerf);
  }
  for (std::size_t i = 0; i < p.magnets.size(); ++i)
    for (std::size_t j = i + 1; j < p.magnets.size(); ++j)
      EXPECT_GT(distance(p.magnets[i].piece_face_r * p.magnets[i].direction,
                         p.magnets[j].piece_face_r * p.magnets[j].direction),
                2 * opt.diameter);
}

TEST_F(SphereShell, CoreHoleSharesTheRadialLine) {
  const auto outline = ragged_fragment({0.3, 1, -0.2}, 0.3);
  MagnetOptions opt;
  MagnetPlacement p = place_magnets(outline, *shell_, core_, opt, 0);
  ASSERT_FALSE(p.magnets.empty());
  for (const Magnet& m : p.magnets) {
    EXPECT_NEAR(m.core_face_r, 99.5, 0.1);
    const HoleCylinder a = piece_hole(m, opt), b = core_hole(m, opt);
    EXPECT_LT(norm(cross(a.axis, b.axis)) * a.r1, 1e-9);
    EXPECT_LT(b.r1, m.piece_face_r);    // the core hole never reaches the piece
    EXPECT_GT(a.r0 + 1e-9, b.r1 - 10);  // both start near the gap
    EXPECT_GE(b.r1 - b.r0, opt.height + opt.depth_clearance);
  }
  EXPECT_TRUE(check_core_holes({core_hole(p.magnets[0], opt)}, opt).empty());
}

// On a face slanted to the radial lines (a cube's, seen from its centre), the holes run along the
// face normal, so each magnet sits the same depth below the face all round; the core's hole is on
// the same line, the same depth below the core's face.
TEST(MagnetDepth, HolesFollowTheFaceNormalOnASlantedFace) {
  const TriMesh shell_mesh = testing::cube_shell(100, 110), core_mesh = testing::cube(99.5);
  const Bvh shell = build_bvh(shell_mesh), core = build_bvh(core_mesh);
  MagnetOptions opt;
  opt.area_per_magnet = 1000;
  const auto outline = ragged_fragment({1, 0.45, 0.3}, 0.25, 24, 0.1);
  const MagnetPlacement p = place_magnets(outline, shell, &core, opt, 0);
  ASSERT_GE(p.magnets.size(), 2u) << (p.problems.empty() ? "" : p.problems.front());
  const double want = opt.height + opt.depth_clearance;
  for (const Magnet& m : p.magnets) {
    EXPECT_GT(dot(hole_axis(m), {1, 0, 0}), 1 - 1e-9);  // the x face's normal
    EXPECT_LT(dot(m.direction, {1, 0, 0}), 0.97);       // though the radial line is slanted
    EXPECT_NEAR(m.hole_depth, want, 1e-6);
    EXPECT_NEAR(m.core_hole_depth, want, 1e-6);
    const HoleCylinder a = piece_hole(m, opt), b = core_hole(m, opt);
    // Bottoms: the piece's 4.3 mm beyond the inner face x = 100, the core's 4.3 mm inside x = 99.5.
    EXPECT_NEAR((a.origin + a.r1 * a.axis).x, 100 + want, 1e-6);
    EXPECT_NEAR((b.origin + b.r0 * b.axis).x, 99.5 - want, 1e-6);
    EXPECT_LT(norm(cross(a.axis, b.axis)), 1e-12);
    EXPECT_LT(norm(cross(b.origin - a.origin, a.axis)), 1e-9);  // one line
    for (const Vec3& q : hole_prism_points(a, opt.sides))       // the rim keeps its margin
      EXPECT_GE(distance_to_walls(outline, q), opt.edge_margin - 1e-6);
  }
}

// Beside a crease of the face (the inside corner of a box) a hole's disc fits one face or is
// refused: every hole's axis is a face normal and its magnet keeps one depth below the face.
TEST(MagnetDepth, NoHoleAcrossACreaseOfTheFace) {
  const Bvh shell = build_bvh(testing::cube_shell(100, 110));
  MagnetOptions opt;
  opt.edge_margin = 0, opt.area_per_magnet = 50;  // holes wherever the face allows
  const auto outline = ragged_fragment({1, 1, 0.2}, 0.12, 24, 0.0);  // around the x = y edge
  const MagnetPlacement p = place_magnets(outline, shell, nullptr, opt, 0);
  ASSERT_FALSE(p.magnets.empty());
  const double rh = prism_radius((opt.diameter + opt.diameter_clearance) / 2, opt.sides);
  for (const Magnet& m : p.magnets) {
    EXPECT_GT(std::max(std::abs(hole_axis(m).x), std::abs(hole_axis(m).y)), 1 - 1e-9);
    EXPECT_LE(m.face_unevenness, 0.5);
    EXPECT_GE(m.hole_depth, opt.height + opt.depth_clearance - 1e-9);
    EXPECT_LE(m.hole_depth, opt.height + opt.depth_clearance + 0.5);
    // Measured on the cube, along the hole's axis: the face over the rim (16 lines, half of
    // them between the lines the placement cast) stays within 0.5 mm of the face at the axis,
    // and the bottom lies the magnet's height plus clearance below every point of it.
    const HoleCylinder h = piece_hole(m, opt);
    const Vec3 u =
        normalized(cross(h.axis, std::abs(h.axis.x) < 0.9 ? Vec3{1, 0, 0} : Vec3{0, 1, 0}));
    const Vec3 w = cross(h.axis, u);
    const Vec3 face = m.piece_face_r * m.direction;
    double lo = 1e9, hi = -1e9;
    for (int k = 0; k < 16; ++k) {
      const double a = 2 * std::numbers::pi * k / 16;
      const Vec3 o = face + rh * (std::cos(a) * u + std::sin(a) * w);
      const std::vector<double> t = line_hits(shell, o, h.axis);
      double entry = 1e9;
      for (std::size_t j = 0; j < t.size(); j += 2)
        if (std::abs(t[j]) < std::abs(entry)) entry = t[j];
      lo = std::min(lo, entry), hi = std::max(hi, entry);
    }
    EXPECT_LE(hi - lo, 0.6);
    EXPECT_GE(m.hole_depth - hi, opt.height + opt.depth_clearance - 1e-6);
  }
  // Holes on both faces: the fragment straddles the crease.
  std::size_t on_x = 0;
  for (const Magnet& m : p.magnets) on_x += std::abs(hole_axis(m).x) > 0.5;
  EXPECT_GT(on_x, 0u);
  EXPECT_LT(on_x, p.magnets.size());
}

TEST_F(SphereShell, ThinWallIsReportedNotHoled) {
  const Bvh thin = build_bvh(sphere_shell(100, 104, 60));
  MagnetPlacement p =
      place_magnets(ragged_fragment({1, 0, 0}, 0.3), thin, nullptr, MagnetOptions{}, 0);
  EXPECT_TRUE(p.magnets.empty());
  ASSERT_EQ(p.problems.size(), 1u);
  EXPECT_NE(p.problems[0].find("wall too thin"), std::string::npos) << p.problems[0];
}

TEST_F(SphereShell, CoreHolesAvoidSpindleAndSectionCuts) {
  // A fragment straddling the cut plane y = 0 near the x axis, and one at the top around the
  // spindle.
  MagnetOptions opt;
  for (Vec3 c : {Vec3{1, 0, 0.1}, Vec3{0.05, 0.02, 1}}) {
    const auto outline = ragged_fragment(c, 0.35);
    MagnetPlacement p = place_magnets(outline, *shell_, core_, opt, 0);
    std::vector<HoleCylinder> holes;
    for (const Magnet& m : p.magnets) holes.push_back(core_hole(m, opt));
    EXPECT_TRUE(check_core_holes(holes, opt).empty());
    EXPECT_FALSE(p.magnets.empty());
  }
  // The check itself: a hole on the cut plane and one along the spindle.
  HoleCylinder cut{{1, 0, 0}, 90, 99, 3.1}, spindle{normalized(Vec3{0.01, 0, 1}), 90, 99, 3.1};
  auto problems = check_core_holes({cut}, opt);
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_NE(problems[0].find("section cut at 0 deg"), std::string::npos) << problems[0];
  opt.sections = 0;
  problems = check_core_holes({spindle, cut}, opt);
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_NE(problems[0].find("core hole 1: opens into the spindle"), std::string::npos)
      << problems[0];
}

// An open vessel's core is cut at its mouth plane (here x = 96: the sphere's cap beyond it is
// gone): a fragment over that plane gets magnets only where the core hole stays below it.
TEST_F(SphereShell, CoreHolesStayBelowTheMouthTheCoreIsCutAt) {
  MagnetOptions opt;
  opt.sections = 0;
  const auto outline = ragged_fragment({1, 0.05, 0.02}, 0.45);
  auto beyond = [&](const MagnetPlacement& p) {
    int n = 0;
    for (const Magnet& m : p.magnets) {
      HoleCylinder h = core_hole(m, opt);
      h.r1 = m.core_face_r;
      double most = -1e9;
      for (const Vec3& q : hole_prism_points(h, opt.sides)) most = std::max(most, q.x - 96);
      n += most > -opt.skin;
    }
    return n;
  };
  const MagnetPlacement uncut = place_magnets(outline, *shell_, core_, opt, 0);
  ASSERT_GT(beyond(uncut), 0) << "the fragment must have holes beyond the plane without the cut";
  opt.core_cut = CutPlane{{96, 0, 0}, {1, 0, 0}};
  const MagnetPlacement cut = place_magnets(outline, *shell_, core_, opt, 0);
  EXPECT_EQ(beyond(cut), 0);
  EXPECT_FALSE(cut.magnets.empty()) << "the fragment's rim below the plane still holds magnets";
}

TEST_F(SphereShell, GivenPointsAreCheckedAndFailuresNamed) {
  const auto outline = ragged_fragment({1, 0.2, 0.3}, 0.4);
  const Vec3 centre = interior_point(outline);
  const Vec3 near_edge = normalized(outline[0] * 0.98 + centre * 0.02);
  const Vec3 elsewhere{-1, 0, 0};
  MagnetPlacement p = magnets_at({centre * 50, near_edge, elsewhere}, outline, *shell_, nullptr,
                                 MagnetOptions{}, 0);
  ASSERT_EQ(p.magnets.size(), 1u);
  EXPECT_LT(distance(p.magnets[0].direction, normalized(centre)), 1e-12);
  ASSERT_EQ(p.problems.size(), 1u);
  EXPECT_NE(p.problems[0].find("magnet point 2"), std::string::npos) << p.problems[0];
  EXPECT_NE(p.problems[0].find("fracture edge"), std::string::npos) << p.problems[0];
}

TEST_F(SphereShell, PointsInBasePiecesAreReported) {
  // Two hemispheres: z >= 0 (piece 1, a base piece) and z <= 0 (piece 2).
  std::vector<Vec3> top, bottom;
  for (int i = 0; i < 8; ++i) {
    const double a = 2 * std::numbers::pi * i / 8;
    top.push_back({std::cos(a), std::sin(a), 0});
  }
  bottom.assign(top.rbegin(), top.rend());
  auto placements = magnets_from_points({{0, 0, 1}, {0.3, 0.1, -1}}, {top, bottom}, {0}, *shell_,
                                        nullptr, MagnetOptions{}, 0);
  ASSERT_EQ(placements.size(), 2u);
  EXPECT_TRUE(placements[0].magnets.empty());
  ASSERT_EQ(placements[0].problems.size(), 1u);
  EXPECT_NE(placements[0].problems[0].find("magnet point 1 lies in base piece 1"),
            std::string::npos);
  EXPECT_EQ(placements[1].magnets.size(), 1u);
  EXPECT_TRUE(placements[1].problems.empty());
}

TEST_F(SphereShell, APieceThatTookALoosePartMayLieOnItsDonorsWalls) {
  // Fragments around +x (the piece's own) and +y (the donor's, pattern.adopt).
  auto n = [](double x, double y, double z) { return normalized(Vec3{x, y, z}); };
  const std::vector<Vec3> own{n(1, -1, -1), n(1, 1, -1), n(1, 1, 1), n(1, -1, 1)},
      donor{n(1, 1, -1), n(-1, 1, -1), n(-1, 1, 1), n(1, 1, 1)};
  // A triangle inside the shell's material on the donor's top wall (the plane z = y),
  // far from every wall of the piece's own sector.
  const double a = 105 / std::sqrt(2.0);
  TriMesh piece;
  piece.vertices = {{0, a, a}, {1, a - 0.5, a - 0.5}, {-1, a - 0.5, a - 0.5}};
  piece.triangles = {{0, 1, 2}};
  MagnetCheckOptions co;
  const MagnetCheck alone = check_magnets("piece_02", piece, *shell_, own, 0, {}, {}, {}, co);
  EXPECT_EQ(alone.unexplained_vertices, 3u);
  co.also_in = {donor};
  const MagnetCheck adopted = check_magnets("piece_02", piece, *shell_, own, 0, {}, {}, {}, co);
  EXPECT_EQ(adopted.unexplained_vertices, 0u);
  EXPECT_TRUE(adopted.ok());
}

TEST_F(SphereShell, AVertexOnAHandoverBoxFaceIsExplainedOneInsideItIsNot) {
  // The piece around +x gave a loose part away in a box (pattern.adopt) whose corner touches
  // its main body: that corner is a vertex of the piece, on no shell face and no wall of its
  // own (sydney's donor piece failed verify on one such vertex). The box's middle is not.
  auto n = [](double x, double y, double z) { return normalized(Vec3{x, y, z}); };
  const std::vector<Vec3> own{n(1, -1, -1), n(1, 1, -1), n(1, 1, 1), n(1, -1, 1)};
  MagnetCheckOptions::Box box{
      {n(1, -0.1, -0.1), n(1, 0.1, -0.1), n(1, 0.1, 0.1), n(1, -0.1, 0.1)}, 104, 106};
  TriMesh piece;
  piece.vertices = {n(1, 0.1, 0.1) * 104, n(1, 0.1, -0.1) * 106, n(1, 0, 0) * 105};
  piece.triangles = {{0, 1, 2}};
  MagnetCheckOptions co;
  const MagnetCheck alone = check_magnets("piece_06", piece, *shell_, own, 0, {}, {}, {}, co);
  EXPECT_EQ(alone.unexplained_vertices, 3u);
  co.boxes = {box};
  const MagnetCheck gave = check_magnets("piece_06", piece, *shell_, own, 0, {}, {}, {}, co);
  EXPECT_EQ(gave.unexplained_vertices, 1u);  // the box's middle
}

TEST(MagnetPoints, ReadsThreeNumbersALineAndNamesBadLines) {
  const test::TempDir tmp("magnet-points");
  const auto path = tmp / "points.txt";
  { std::ofstream(path) << "# directions\n1 0 0\n0, 1, 0  # comma separated\n\n"; }
  auto pts = read_magnet_points(path.string());
  ASSERT_EQ(pts.size(), 2u);
  EXPECT_EQ(pts[1].y, 1);
  { std::ofstream(path) << "1 0\n"; }
  EXPECT_THROW(read_magnet_points(path.string()), InputError);
  std::filesystem::remove(path);
  EXPECT_THROW(read_magnet_points(path.string()), InputError);
}

TEST(MagnetOptionsCheck, RejectsNonsense) {
  Bvh empty;
  MagnetOptions opt;
  opt.k_max = 0;
  EXPECT_THROW(place_magnets({{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}, empty, nullptr, opt, 0),
               ConfigError);
}

}  // namespace
}  // namespace sherd

#include "sherd/puzzle/magnet_plan.h"

namespace sherd {
namespace {

TEST_F(SphereShell, PlanSkipsBaseAndEmptyPiecesAndRoundTripsThroughJson) {
  std::vector<std::vector<Vec3>> outlines{ragged_fragment({1, 0, 0.2}, 0.3),
                                          ragged_fragment({-1, 0, 0.2}, 0.3),
                                          ragged_fragment({0, 1, 0.2}, 0.3)};
  MagnetOptions opt;
  MagnetPlan plan = plan_magnets(outlines, {true, true, false}, {1}, *shell_, core_, opt, 0.2);
  ASSERT_EQ(plan.pieces.size(), 3u);
  EXPECT_FALSE(plan.pieces[0].magnets.empty());
  EXPECT_TRUE(plan.pieces[1].magnets.empty());  // base
  EXPECT_TRUE(plan.pieces[2].magnets.empty());  // no material
  EXPECT_EQ(core_holes(plan, opt).size(), plan.pieces[0].magnets.size());
  const nlohmann::json j = placement_to_json(plan.pieces[0]);
  MagnetPlacement back = placement_from_json(nlohmann::json::parse(j.dump()), "plan.json");
  ASSERT_EQ(back.magnets.size(), plan.pieces[0].magnets.size());
  EXPECT_EQ(back.magnets[0].direction, plan.pieces[0].magnets[0].direction);
  EXPECT_EQ(back.magnets[0].hole_depth, plan.pieces[0].magnets[0].hole_depth);
  EXPECT_THROW(placement_from_json(nlohmann::json::object(), "plan.json"), InputError);
}

}  // namespace
}  // namespace sherd
