#include "sherd/verify/verify.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <optional>

#include "shell_fixtures.h"
#include "sherd/mesh/raycast.h"
#include "sherd/mesh/read_mesh.h"
#include "sherd/verify/puzzle_check.h"
#include "temp_dir.h"

namespace sherd {
namespace {

namespace fs = std::filesystem;

const std::vector<Vec3> kOctant = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};

double outside(const std::vector<Vec3>& outline, const Vec3& p) {
  return distance_outside_sector(outline, PolygonLocator(outline), p);
}

// A closed, outward tetrahedron with corners at a, b, c, d (d on the positive side of abc).
TriMesh tetrahedron(Vec3 a, Vec3 b, Vec3 c, Vec3 d) {
  TriMesh m;
  m.vertices = {a, b, c, d};
  m.triangles = {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {2, 0, 3}};
  return m;
}

TEST(Verify, PointsInsideAnOctantAreNotOutside) {
  EXPECT_EQ(outside(kOctant, {1, 2, 3}), 0.0);
  EXPECT_EQ(outside(kOctant, {5, 0.001, 0.001}), 0.0);
}

TEST(Verify, DistanceOutsideIsTheDistanceToTheNearestWall) {
  EXPECT_NEAR(outside(kOctant, {3, 2, -0.5}), 0.5, 1e-12);
  EXPECT_NEAR(outside(kOctant, {-0.25, 4, 4}), 0.25, 1e-12);
  // Beyond two walls: the distance to the edge ray along +z.
  EXPECT_NEAR(outside(kOctant, {-3, -4, 10}), 5.0, 1e-12);
  // Near the antipode of the site.
  EXPECT_GT(outside(kOctant, {-1, -1, -1}), 1.0);
}

TEST(Verify, NonConvexOutlineContainment) {
  // An L-shaped fragment around the north pole: a notch cut out of a square.
  std::vector<Vec3> l = {normalized({-1, -1, 3}), normalized({1, -1, 3}), normalized({1, 0, 3}),
                         normalized({0, 0, 3}),   normalized({0, 1, 3}),  normalized({-1, 1, 3})};
  EXPECT_EQ(outside(l, {-0.5, 0.5, 3}), 0.0);
  EXPECT_EQ(outside(l, {0.5, -0.5, 3}), 0.0);
  EXPECT_GT(outside(l, {0.5, 0.5, 3}), 0.1);  // in the notch
}

TEST(Verify, GoodPieceInsideItsSectorPasses) {
  const test::TempDir tmp("verify");
  fs::path stl = tmp / "good.stl";
  write_stl(tetrahedron({1, 0.1, 0.1}, {0.1, 1, 0.1}, {0.1, 0.1, 1}, {2, 2, 2}), stl);
  PieceCheck c = check_piece({"piece_01", stl, kOctant, true}, {});
  EXPECT_TRUE(c.ok()) << (c.problems.empty() ? "" : c.problems[0]);
  EXPECT_TRUE(c.closed);
  EXPECT_EQ(c.components, 1u);
  EXPECT_GT(c.volume, 0);
}

TEST(Verify, PieceStickingOutOfItsSectorFails) {
  const test::TempDir tmp("verify");
  fs::path stl = tmp / "out.stl";
  write_stl(tetrahedron({1, 0.1, 0.1}, {0.1, 1, 0.1}, {0.1, 0.1, 1}, {2, 2, -1}), stl);
  PieceCheck c = check_piece({"piece_01", stl, kOctant, true}, {});
  EXPECT_FALSE(c.ok());
  EXPECT_NEAR(c.max_outside, 1.0, 1e-6);
  // A piece that received a loose part of the octant below (pattern.adopt) may reach into it.
  PieceSpec spec{"piece_01", stl, kOctant, true};
  spec.also_in = {{{1, 0, 0}, {0, 0, -1}, {0, 1, 0}}};
  EXPECT_TRUE(check_piece(spec, {}).ok());
}

TEST(Verify, GatesNameLoosePartsNarrowPiecesAndMissingMagnets) {
  PieceCheck c;
  c.name = "piece_03";
  c.present = true;
  c.triangles = 100;
  c.components = 1;
  PieceGates g;
  g.needs_magnets = true;
  EXPECT_TRUE(gate_problems(c, {80}, 2, g).empty());
  c.components = 2;
  c.part_volumes = {10000, 1600};
  auto p = gate_problems(c, {80}, 2, g);
  ASSERT_EQ(p.size(), 1u);
  EXPECT_NE(p[0].find("in 2 parts (10.0 cm³, 1.6 cm³)"), std::string::npos) << p[0];
  c.part_volumes = {10000, 0.2};  // a speck, not a chip
  EXPECT_TRUE(gate_problems(c, {80}, 2, g).empty());
  p = gate_problems(c, {40}, 0, g);
  ASSERT_EQ(p.size(), 2u);
  EXPECT_NE(p[0].find("40.0 mm across, less than search.min_size_across = 50.8 mm"),
            std::string::npos)
      << p[0];
  EXPECT_NE(p[1].find("0 magnet holes found, magnets.k_min is 1"), std::string::npos) << p[1];
  g.needs_magnets = false;  // a base piece, or a puzzle with no core
  EXPECT_EQ(gate_problems(c, {80}, 0, g).size(), 0u);
  g.printed = false;  // fused to the core
  EXPECT_TRUE(gate_problems(c, {10}, 0, g).empty());
}

TEST(Verify, PieceInTwoPartsReportsBothVolumes) {
  const test::TempDir tmp("verify");
  fs::path stl = tmp / "two.stl";
  TriMesh a = tetrahedron({10, 1, 1}, {1, 10, 1}, {1, 1, 10},
                          {20, 20, 20});  // mm: parts of 1.4 and 1.6 cm³
  TriMesh b = tetrahedron({50, 10, 10}, {10, 50, 10}, {10, 10, 50}, {52, 52, 52});
  const auto base = static_cast<std::uint32_t>(a.vertices.size());
  a.vertices.insert(a.vertices.end(), b.vertices.begin(), b.vertices.end());
  for (auto t : b.triangles) a.triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
  write_stl(a, stl);
  PieceCheck c = check_piece({"piece_01", stl, kOctant, true}, {});
  EXPECT_EQ(c.components, 2u);
  ASSERT_EQ(c.part_volumes.size(), 2u);
  EXPECT_GT(c.part_volumes[0], c.part_volumes[1]);
  EXPECT_FALSE(gate_problems(c, {100}, 1, {}).empty());
}

TEST(Verify, OpenPieceFailsAndMissingPieceIsReported) {
  const test::TempDir tmp("verify");
  fs::path stl = tmp / "open.stl";
  TriMesh t = tetrahedron({1, 0.1, 0.1}, {0.1, 1, 0.1}, {0.1, 0.1, 1}, {2, 2, 2});
  t.triangles.pop_back();
  write_stl(t, stl);
  EXPECT_FALSE(check_piece({"piece_01", stl, kOctant, true}, {}).closed);
  PieceCheck missing = check_piece({"piece_02", tmp / "nope.stl", kOctant, true}, {});
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.problems[0].find("missing"), std::string::npos);
}

TEST(Verify, VolumesMustAddUpToTheShell) {
  const test::TempDir tmp("verify");
  fs::path stl = tmp / "vol.stl";
  TriMesh t = tetrahedron({1, 0.1, 0.1}, {0.1, 1, 0.1}, {0.1, 0.1, 1}, {2, 2, 2});
  write_stl(t, stl);
  double v = check_piece({"p", stl, kOctant, true}, {}).volume;
  EXPECT_TRUE(verify_pieces({{"p", stl, kOctant, true}}, v * 1.0005, {}).ok());
  VerifyReport bad = verify_pieces({{"p", stl, kOctant, true}}, v * 1.01, {});
  EXPECT_FALSE(bad.ok());
  EXPECT_NEAR(bad.relative_volume_error, 0.01 / 1.01, 1e-9);
}

}  // namespace
}  // namespace sherd

namespace sherd {
namespace {

// Points of a sphere of radius r around O with z above `z_above`.
std::vector<Vec3> sphere_points(double r, double z_above) {
  std::vector<Vec3> out;
  for (const Vec3& d : testing::sphere_directions(3000))
    if (r * d.z > z_above) out.push_back(d * r);
  return out;
}

// A puzzle of one octant piece (and a core section) checked against print.bed.
PuzzleCheck check_on_bed(const TriMesh& piece, const TriMesh& section, std::optional<Bed> bed) {
  const test::TempDir tmp("verify-bed");
  write_stl(piece, tmp / "piece_01.stl");
  write_stl(section, tmp / "core_section_1.stl");
  Plan plan;
  PlannedPiece p;
  p.name = "piece_01";
  p.outline = kOctant;
  plan.pieces.push_back(p);
  Pattern pattern;
  pattern.fragments.push_back({kOctant, normalized(Vec3{1, 1, 1}), {}});
  PuzzleCheckOptions opt;
  opt.magnets_enabled = false;
  opt.bed = bed;
  return check_puzzle(
      plan, pattern, piece, [&](const std::string& name) { return tmp / (name + ".stl"); },
      {"core_section_1"}, opt);
}

bool names_bed(const std::vector<std::string>& problems) {
  return std::any_of(problems.begin(), problems.end(), [](const std::string& p) {
    return p.find("does not fit print.bed") != std::string::npos;
  });
}

TEST(Verify, PartLargerThanThePrintBedFails) {
  // 390 mm long: longer than the default bed's diagonal, in no orientation on it.
  const TriMesh long_piece = tetrahedron({400, 5, 5}, {5, 60, 5}, {5, 5, 60}, {100, 60, 60});
  const TriMesh short_piece = tetrahedron({200, 5, 5}, {5, 60, 5}, {5, 5, 60}, {100, 60, 60});
  PuzzleCheck c = check_on_bed(long_piece, short_piece, Bed{});
  ASSERT_EQ(c.pieces.size(), 1u);
  EXPECT_TRUE(names_bed(c.pieces[0].problems));
  ASSERT_TRUE(c.pieces[0].bed_fit);
  EXPECT_GT(c.pieces[0].bed_fit->width, 300);
  ASSERT_EQ(c.core.size(), 1u);
  EXPECT_FALSE(names_bed(c.core[0].problems));
  EXPECT_FALSE(c.ok());
  // A core section too long fails the same way; a bed large enough takes both.
  c = check_on_bed(short_piece, long_piece, Bed{});
  EXPECT_FALSE(names_bed(c.pieces[0].problems));
  EXPECT_TRUE(names_bed(c.core[0].problems))
      << (c.core[0].problems.empty() ? "" : c.core[0].problems[0]);
  c = check_on_bed(long_piece, long_piece, Bed{450, 450, 450});
  EXPECT_FALSE(names_bed(c.pieces[0].problems));
  EXPECT_FALSE(names_bed(c.core[0].problems));
}

TEST(PullOff, ACapComesOffAndASleeveDoesNot) {
  const Bvh core = build_bvh(testing::uv_sphere(50, 32, 64));
  // A cap of a 10 mm shell over the top of the core slides off upwards.
  std::vector<Vec3> cap = sphere_points(50.5, 30), outer = sphere_points(60.5, 36);
  cap.insert(cap.end(), outer.begin(), outer.end());
  EXPECT_LT(pull_off_share(cap, core), kPullOffTolerance);
  // A band around the core's equator (|z| < 20) has nowhere to go.
  std::vector<Vec3> band;
  for (const Vec3& p : sphere_points(50.5, -50))
    if (std::abs(p.z) < 20) band.push_back(p);
  EXPECT_GT(pull_off_share(band, core), 0.3);
  // More than a hemisphere (z > -20) locks too, however it is pulled within 60 degrees.
  EXPECT_GT(pull_off_share(sphere_points(50.5, -20), core), kPullOffTolerance);
}

}  // namespace
}  // namespace sherd
