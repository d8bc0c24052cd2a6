#include "sherd/shell/shell.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <numbers>
#include <regex>
#include <string>

#include "shell_fixtures.h"
#include "sherd/base/errors.h"
#include "sherd/mesh/measure.h"
#include "sherd/mesh/raycast.h"
#include "sherd/mesh/topology.h"
#include "sherd/mesh/urn.h"
#include "sherd/shell/offset.h"

namespace sherd {
namespace {

using testing::box_with_fin;
using testing::sphere_directions;
using testing::urn_outer_surface;
using testing::uv_sphere;

double ball(double r) { return 4.0 / 3.0 * std::numbers::pi * r * r * r; }

void expect_closed(const TriMesh& m, const char* what) {
  TopologyReport r = analyze(m);
  EXPECT_TRUE(r.closed()) << what << ": " << r.summary();
  EXPECT_TRUE(r.consistently_oriented) << what << ": " << r.summary();
  EXPECT_GT(r.volume, 0) << what;
}

TEST(Shell, SphereOffsetsAreClosedAtTheRightDepth) {
  TriMesh scan = uv_sphere(40, 64, 128);
  ShellOptions opt;
  opt.thickness = 5;
  opt.voxel = 0.5;
  ShellSurfaces s = make_shell_surfaces(scan, opt);
  EXPECT_FALSE(s.mouth);
  expect_closed(s.outer, "outer");
  expect_closed(s.inner, "inner");
  expect_closed(s.core, "core");
  EXPECT_NEAR(signed_volume(s.outer), ball(40), 0.005 * ball(40));
  EXPECT_NEAR(signed_volume(s.inner), ball(35), 0.01 * ball(35));
  EXPECT_NEAR(signed_volume(s.core), ball(34.5), 0.01 * ball(34.5));
  // Wall thickness along rays from O, within one voxel of t.
  Bvh outer = build_bvh(s.outer), inner = build_bvh(s.inner);
  int good = 0, total = 0;
  for (Vec3 d : sphere_directions(400)) {
    auto ho = ray_hits(outer, {}, d), hi = ray_hits(inner, {}, d);
    ASSERT_FALSE(ho.empty());
    ASSERT_FALSE(hi.empty());
    ++total;
    if (std::abs(ho.front() - hi.front() - opt.thickness) <= s.voxel) ++good;
  }
  EXPECT_GE(good, 0.95 * total);
  // The inner surface lies strictly inside the outer one.
  for (const Vec3& v : s.inner.vertices) ASSERT_TRUE(is_inside(outer, v));
}

// Levels on both sides of the surface at once, one of them 12 voxels deep: each
// lies at its distance, on its side, closed (the bands reach every level asked for).
TEST(LevelSetOffsets, LevelsInsideAndOutsideLieAtTheirDistance) {
  const TriMesh ball_mesh = uv_sphere(20, 48, 96);
  const Bvh bvh = build_bvh(ball_mesh);
  const double voxel = 0.5;
  const std::vector<double> depths{-1.5, 0.5, 6};
  LevelSetOffsets sets = level_set_offsets(ball_mesh, voxel, depths, 0);
  ASSERT_EQ(sets.surfaces.size(), depths.size());
  for (std::size_t i = 0; i < depths.size(); ++i) {
    const TriMesh& m = sets.surfaces[i];
    SCOPED_TRACE(::testing::Message() << "depth " << depths[i]);
    expect_closed(m, "level");
    double worst = 0;
    for (const Vec3& v : m.vertices) {
      EXPECT_EQ(is_inside(bvh, v), depths[i] > 0);
      worst = std::max(worst, std::abs(distance_to_surface(bvh, v) - std::abs(depths[i])));
    }
    EXPECT_LT(worst, 0.25 * voxel);
    EXPECT_NEAR(signed_volume(m), ball(20 - depths[i]), 0.01 * ball(20 - depths[i]));
  }
  EXPECT_GE(sets.deepest, 6 + voxel);
}

TEST(Shell, FinThinnerThanTwiceTheWallStaysSolid) {
  TriMesh scan = box_with_fin(4);
  ShellOptions opt;
  opt.thickness = 10;
  opt.voxel = 1;
  ShellSurfaces s = make_shell_surfaces(scan, opt);
  expect_closed(s.inner, "inner");
  expect_closed(s.core, "core");
  Box b = bounding_box(s.inner);
  EXPECT_LT(b.max.x, 50 + s.voxel) << "the cavity reaches into the 4 mm fin";
  EXPECT_NEAR(b.min.x, 10, s.voxel);
  // Nowhere does the offset fold over: every inner point is t from the outer surface.
  Bvh outer = build_bvh(s.outer);
  for (const Vec3& v : s.inner.vertices) ASSERT_NEAR(distance_to_surface(outer, v), 10, s.voxel);
  EXPECT_NEAR(signed_volume(s.inner), 40.0 * 40 * 40, 0.02 * 40 * 40 * 40);
}

TEST(Shell, AMouthWoundTheWrongWayStillFacesOutOfTheSolid) {
  // A scan of mixed orientation can wind its mouth loop against the rest (a range scan with a
  // hole in its side); a normal into the solid would clip the whole core away.
  UrnProfile profile = read_urn_profile(SHERD_SOURCE_DIR "/examples/saltdean-urn/profile.json");
  TriMesh scan = urn_outer_surface(profile, 48, 3);
  auto loops = boundary_loops(scan);
  ASSERT_EQ(loops.size(), 1u);
  EXPECT_NEAR(describe_mouth(scan, loops[0]).normal.z, 1, 1e-9);
  for (auto& t : scan.triangles) std::swap(t[1], t[2]);  // every face, so the loop, turned
  loops = boundary_loops(scan);
  ASSERT_EQ(loops.size(), 1u);
  const MouthLoop m = describe_mouth(scan, loops[0]);
  EXPECT_NEAR(m.normal.z, 1, 1e-9);
  EXPECT_NEAR(m.centre.z, profile.height(), 1e-9);
}

TEST(Shell, OpenUrnKeepsItsMouthOpen) {
  UrnProfile profile = read_urn_profile(SHERD_SOURCE_DIR "/examples/saltdean-urn/profile.json");
  TriMesh scan = urn_outer_surface(profile, 96, 3);
  ASSERT_EQ(boundary_loops(scan).size(), 1u);
  ShellOptions opt;
  opt.voxel = 2;
  ShellSurfaces s = make_shell_surfaces(scan, opt);
  ASSERT_TRUE(s.mouth);
  EXPECT_NEAR(s.mouth->normal.z, 1, 1e-9);
  EXPECT_NEAR(s.mouth->centre.z, profile.height(), 1e-9);
  expect_closed(s.outer, "outer");
  expect_closed(s.inner, "inner");
  expect_closed(s.core, "core");
  double rim = profile.height();
  EXPECT_GT(bounding_box(s.inner).max.z, rim + s.voxel) << "the cavity must open through the mouth";
  EXPECT_GT(bounding_box(s.core).max.z, rim) << "the core must reach the rim";
  // Wall thickness where the wall exists (below the rim), from O inside the pot.
  Bvh outer = build_bvh(s.outer), inner = build_bvh(s.inner);
  Vec3 o{0, 0, 150};
  int good = 0, total = 0;
  for (Vec3 d : sphere_directions(600)) {
    auto hi = ray_hits(inner, o, d);
    if (hi.empty()) continue;
    Vec3 p = o + d * hi.front();
    if (p.z > rim - opt.thickness - 2 * s.voxel) continue;  // the mouth: no wall above
    ++total;
    if (std::abs(distance_to_surface(outer, p) - opt.thickness) <= s.voxel) ++good;
  }
  EXPECT_GT(total, 400);
  EXPECT_GE(good, 0.95 * total);
}

// The paper's open urn with its core cut to what O sees: the inner face is the cut core
// grown by the clearance (the first look at 2 voxels changes none of that), so the core
// lies inside it everywhere, about the clearance away.
TEST(StarShell, TheCoreKeepsItsClearanceFromTheInnerFaceAllOver) {
  UrnProfile profile = read_urn_profile(SHERD_SOURCE_DIR "/examples/saltdean-urn/profile.json");
  TriMesh scan = urn_outer_surface(profile, 128, 3);
  const double mid = profile.height() / 2;  // O half way up, as the frame puts it
  for (Vec3& v : scan.vertices) v.z -= mid;
  ShellOptions opt;  // the defaults: 1 mm voxels on the urn
  std::vector<std::string> notes;
  ShellSurfaces s = star_shell_surfaces(scan, opt, 45, notes);
  ASSERT_EQ(notes.size(), 1u);
  EXPECT_EQ(notes[0].rfind("core cut to what O sees", 0), 0u) << notes[0];
  EXPECT_DOUBLE_EQ(s.voxel, shell_voxel(scan, opt));
  expect_closed(s.inner, "inner");
  expect_closed(s.core, "core");
  // Below the mouth plane (the core is cut there), from the core's vertices and
  // triangle centres to the inner face, and back.
  const double rim = profile.height() - mid;
  auto gaps = [&](const TriMesh& from, const TriMesh& to, bool inside) {
    const Bvh bvh = build_bvh(to);
    std::vector<double> d;
    auto sample = [&](const Vec3& p) {
      if (p.z > rim - opt.thickness) return;
      if (inside) {
        EXPECT_TRUE(is_inside(bvh, p)) << "a core point outside the inner face";
      }
      d.push_back(distance_to_surface(bvh, p));
    };
    for (const Vec3& v : from.vertices) sample(v);
    for (const auto& t : from.triangles)
      sample((from.vertices[t[0]] + from.vertices[t[1]] + from.vertices[t[2]]) / 3.0);
    std::sort(d.begin(), d.end());
    return d;
  };
  auto at = [](const std::vector<double>& d, double q) {
    return d[static_cast<std::size_t>(q * static_cast<double>(d.size() - 1))];
  };
  const std::vector<double> out = gaps(s.core, s.inner, true), back = gaps(s.inner, s.core, false);
  ASSERT_GT(out.size(), 1000u);
  ASSERT_GT(back.size(), 1000u);
  // The inner face grown along the core's rays is the clearance away at every ray: a level set
  // of the core at 1 mm voxels, simplified, came as near as 0.1 mm at the core's sharp bottom
  // edge, and 0.02 mm short of the clearance in the median.
  for (const auto* d : {&out, &back}) {
    EXPECT_NEAR(at(*d, 0.5), opt.clearance, 0.01) << "the median gap";
    EXPECT_GT(at(*d, 0.01), 0.8 * opt.clearance) << "the gap at the 1 % narrowest";
    EXPECT_LT(at(*d, 0.99), 1.3 * opt.clearance) << "the gap at the 1 % widest";
  }
  EXPECT_GT(out.front(), 0.5 * opt.clearance) << "the narrowest gap (a sharp edge of the core)";
}

TEST(Shell, TooThickSaysTheLargestThatWorks) {
  TriMesh scan = uv_sphere(20, 32, 64);
  ShellOptions opt;
  opt.thickness = 25;
  opt.voxel = 0.5;
  std::string message;
  try {
    make_shell_surfaces(scan, opt);
  } catch (const GeometryError& e) {
    message = e.what();
  }
  std::smatch m;
  ASSERT_TRUE(std::regex_search(message, m, std::regex("use shell.thickness <= ([0-9.]+)")))
      << message;
  double largest = std::stod(m[1]);
  EXPECT_GT(largest, 17);
  EXPECT_LT(largest, 20);
  opt.thickness = largest;
  ShellSurfaces s = make_shell_surfaces(scan, opt);
  EXPECT_FALSE(s.core.triangles.empty());
}

// The bundled urn as a closed two-walled solid, O at its box centre: already a
// shell; the core fills the cavity, clear of the wall, and stops at the mouth.
TEST(CavityCore, ClosedUrnGetsACoreInItsCavityClearOfTheWall) {
  UrnProfile profile = read_urn_profile(SHERD_SOURCE_DIR "/examples/saltdean-urn/profile.json");
  TriMesh urn = make_urn(profile, 20000, UrnSurface::Solid);
  const Vec3 centre = bounding_box(urn).centre();
  for (auto& v : urn.vertices) v -= centre;
  const double clearance = 0.5, voxel = 1.5;
  auto cavity = cavity_core_surfaces(urn, clearance, voxel);
  ASSERT_TRUE(cavity);
  ASSERT_TRUE(cavity->mouth);
  EXPECT_GT(cavity->mouth->normal.z, 0.99);
  expect_closed(cavity->core, "cavity core");
  Bvh wall = build_bvh(urn);
  double nearest = 1e9;
  for (const Vec3& v : cavity->core.vertices) {
    EXPECT_FALSE(is_inside(wall, v)) << "a core vertex lies in the wall";
    nearest = std::min(nearest, distance_to_surface(wall, v));
  }
  // Adaptive meshing moves the surface by a fraction of a voxel (0.25 mm at most seen here).
  EXPECT_GT(nearest, 0.4 * clearance) << "the core must keep most of its clearance from the wall";
  // It fills the cavity: the urn's own inner volume is its capped outer solid minus its wall.
  TriMesh outer = make_urn(profile, 20000, UrnSurface::Outer);
  double cavity_volume = signed_volume(capped_copy(outer)) - signed_volume(urn);
  EXPECT_GT(signed_volume(cavity->core), 0.9 * cavity_volume);
  EXPECT_GT(bounding_box(cavity->core).max.z, cavity->mouth->centre.z)
      << "through the mouth, to be clipped there";
}

// The urn's two-walled solid (3 mm walls) seen from O in its cavity: the faces
// looking away from O are its outer wall and the rim, open at the mouth: the
// open outer scan it was made from with a 3 mm rim (area within 2 %, every
// vertex on the outer wall or the rim).
TEST(OuterSide, OfATwoWalledUrnIsItsOuterWallOpenAtTheMouth) {
  UrnProfile profile = read_urn_profile(SHERD_SOURCE_DIR "/examples/saltdean-urn/profile.json");
  profile.wall_thickness = 3;
  TriMesh urn = make_urn(profile, 20000, UrnSurface::Solid);
  TriMesh outer = make_urn(profile, 20000, UrnSurface::Outer);
  const Vec3 centre = bounding_box(urn).centre();
  for (auto& v : urn.vertices) v -= centre;
  for (auto& v : outer.vertices) v -= centre;
  auto side = outer_side(urn);
  ASSERT_TRUE(side);
  EXPECT_EQ(boundary_loops(*side).size(), 1u) << "open at the mouth only";
  EXPECT_NEAR(surface_area(*side), surface_area(outer), 0.02 * surface_area(outer));
  Bvh wall = build_bvh(outer);
  for (const Vec3& v : side->vertices) ASSERT_LT(distance_to_surface(wall, v), 3.5);
  EXPECT_FALSE(outer_side(uv_sphere(50, 24, 48))) << "O in the material: no outer side";
}

TEST(CavityCore, SolidBallOrArchHasNone) {
  EXPECT_FALSE(cavity_core_surfaces(uv_sphere(50, 24, 48), 0.5, 1.0)) << "O in the material";
  TriMesh off_centre = uv_sphere(50, 24, 48, {0, 0, 80});
  EXPECT_FALSE(cavity_core_surfaces(off_centre, 0.5, 1.0))
      << "O outside, looking at one side of a ball";
}

// Two overlapping balls as one soup, as photogrammetry leaves them: the union
// of their insides is the solid, whatever their triangles do where they cross.
TEST(Shell, OverlappingPartsAreSolidifiedByTheirWindingNumber) {
  TriMesh soup = uv_sphere(40, 32, 64);
  TriMesh other = uv_sphere(40, 32, 64, {30, 0, 0});
  const auto base = static_cast<std::uint32_t>(soup.vertices.size());
  soup.vertices.insert(soup.vertices.end(), other.vertices.begin(), other.vertices.end());
  for (auto t : other.triangles) soup.triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
  ShellOptions opt;
  opt.thickness = 5;
  opt.voxel = 1;
  ShellSurfaces s = winding_shell_surfaces(soup, opt);
  EXPECT_TRUE(s.by_winding_number);
  expect_closed(s.outer, "outer");
  expect_closed(s.inner, "inner");
  expect_closed(s.core, "core");
  // The union of two balls of radius 40 whose centres are 30 apart.
  const double d = 30, r = 40,
               lens = std::numbers::pi * (4 * r + d) * (2 * r - d) * (2 * r - d) / 12;
  const double union_volume = 2 * ball(r) - lens;
  EXPECT_NEAR(signed_volume(s.outer), union_volume, 0.02 * union_volume);
  EXPECT_GT(signed_volume(s.inner), 0.6 * union_volume);
  EXPECT_LT(signed_volume(s.inner), signed_volume(s.outer));
}

// An open scan the repair left with non-manifold edges (here a fin on one edge of the wall
// and a small hole beside it): solidified by its winding number, the mouth kept open and the
// hole capped, with the same inner volume as the clean scan's.
TEST(Shell, AnOpenScanWithNonManifoldEdgesKeepsItsMouthByItsWindingNumber) {
  UrnProfile profile = read_urn_profile(SHERD_SOURCE_DIR "/examples/saltdean-urn/profile.json");
  const TriMesh clean = urn_outer_surface(profile, 96, 3);
  TriMesh scan = clean;
  const auto t = scan.triangles[scan.triangles.size() / 2];
  const Vec3 out =
      scan.vertices[t[0]] + Vec3{scan.vertices[t[0]].x, scan.vertices[t[0]].y, 0} * 0.05;
  scan.vertices.push_back(out);
  scan.triangles.push_back({t[0], t[1], static_cast<std::uint32_t>(scan.vertices.size() - 1)});
  scan.triangles.erase(scan.triangles.begin() + static_cast<long>(scan.triangles.size() / 3));
  ASSERT_GT(analyze(scan).non_manifold_edges, 0u);
  ASSERT_EQ(boundary_loops(scan).size(), 2u);  // the mouth and the hole
  ShellOptions opt;
  opt.voxel = 2;
  const ShellSurfaces s = make_shell_surfaces(scan, opt);
  const ShellSurfaces c = make_shell_surfaces(clean, opt);
  EXPECT_TRUE(s.by_winding_number);
  ASSERT_TRUE(s.mouth);
  EXPECT_NEAR(s.mouth->normal.z, 1, 1e-9);
  EXPECT_NEAR(s.mouth->centre.z, profile.height(), 1e-9);
  expect_closed(s.inner, "inner");
  expect_closed(s.core, "core");
  EXPECT_GT(bounding_box(s.inner).max.z, profile.height() + s.voxel) << "the mouth must stay open";
  EXPECT_NEAR(signed_volume(s.inner), signed_volume(c.inner), 0.03 * signed_volume(c.inner));
  EXPECT_NEAR(signed_volume(s.core), signed_volume(c.core), 0.03 * signed_volume(c.core));
}

// A closed scan that came consistently oriented but that the repair has left with
// non-manifold edges and one half turned the wrong way (as a repair does when it cuts
// non-manifold fans apart and re-orients the rest): its winding number encloses
// nothing, so the scan as it came is solidified instead.
TEST(Shell, AScanBrokenByItsRepairIsSolidifiedAsItCame) {
  const TriMesh as_scanned = uv_sphere(40, 32, 64);
  TriMesh repaired = as_scanned;
  for (auto& t : repaired.triangles) {
    const Vec3 c =
        (repaired.vertices[t[0]] + repaired.vertices[t[1]] + repaired.vertices[t[2]]) / 3.0;
    if (c.z > 0) std::swap(t[1], t[2]);
  }
  const auto fin = repaired.triangles[repaired.triangles.size() / 4];
  repaired.vertices.push_back(repaired.vertices[fin[0]] * 1.1);
  repaired.triangles.push_back(
      {fin[0], fin[1], static_cast<std::uint32_t>(repaired.vertices.size() - 1)});
  ASSERT_GT(analyze(repaired).non_manifold_edges, 0u);
  ShellOptions opt;
  opt.thickness = 5;
  opt.voxel = 1;
  EXPECT_THROW(make_shell_surfaces(repaired, opt), GeometryError)
      << "the repaired mesh alone encloses nothing";
  const ShellSurfaces s = make_shell_surfaces(repaired, opt, &as_scanned);
  EXPECT_TRUE(s.by_winding_number);
  expect_closed(s.outer, "outer");
  expect_closed(s.inner, "inner");
  expect_closed(s.core, "core");
  EXPECT_NEAR(signed_volume(s.outer), ball(40), 0.03 * ball(40));
  EXPECT_NEAR(signed_volume(s.inner), ball(35), 0.04 * ball(35));
  EXPECT_NEAR(signed_volume(s.core), ball(34.5), 0.04 * ball(34.5));
}

// Two closed parts as one mesh (merged vertex lists).
TriMesh two_parts(const TriMesh& a, const TriMesh& b) {
  TriMesh m = a;
  const auto base = static_cast<std::uint32_t>(m.vertices.size());
  m.vertices.insert(m.vertices.end(), b.vertices.begin(), b.vertices.end());
  for (auto t : b.triangles) m.triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
  return m;
}

TEST(Shell, ClosedPartsThroughEachOtherAreOneSolidByTheirWindingNumber) {
  // Two balls of 30 mm, 30 mm apart: each passes through the other (a limb through a body).
  const TriMesh scan =
      two_parts(uv_sphere(30, 32, 64, {-15, 0, 0}), uv_sphere(30, 32, 64, {15, 0, 0}));
  ShellOptions opt;
  opt.thickness = 5;
  opt.voxel = 1;
  opt.by_winding_number = true;
  const ShellSurfaces s = make_shell_surfaces(scan, opt);
  EXPECT_TRUE(s.by_winding_number);
  expect_closed(s.outer, "outer");
  expect_closed(s.core, "core");
  EXPECT_EQ(analyze(s.outer).components, 1u);
  const double r = 30, d = 30;
  const double lens = std::numbers::pi * (4 * r + d) * (2 * r - d) * (2 * r - d) / 12;
  const double both = 2 * ball(r) - lens;  // the union's volume
  EXPECT_NEAR(signed_volume(s.outer), both, 0.03 * both);
  EXPECT_GT(signed_volume(s.core), 0.5 * ball(r));  // one core through both, not one ball's
}

TEST(Shell, SeparateSolidsOfSomeSizeAreNotDroppedSilently) {
  // Two balls that meet at a point (a statuette's halves meeting on its axis).
  const TriMesh scan =
      two_parts(uv_sphere(30, 32, 64, {0, 0, -30}), uv_sphere(25, 32, 64, {0, 0, 25}));
  ShellOptions opt;
  opt.thickness = 5;
  opt.voxel = 1;
  opt.by_winding_number = true;
  try {
    make_shell_surfaces(scan, opt);
    FAIL() << "a second solid of 37 % of the volume was dropped";
  } catch (const GeometryError& e) {
    EXPECT_NE(std::string(e.what()).find("2 separate solids"), std::string::npos) << e.what();
  }
}

TEST(Shell, SeveralOpenLoopsAreRefused) {
  TriMesh scan = uv_sphere(20, 16, 32);
  scan.triangles.erase(scan.triangles.begin() + 100);
  scan.triangles.erase(scan.triangles.begin() + 10);
  EXPECT_EQ(boundary_loops(scan).size(), 2u);
  EXPECT_THROW(make_shell_surfaces(scan, ShellOptions{}), GeometryError);
}

TEST(Shell, BadOptionsAreConfigErrors) {
  TriMesh scan = uv_sphere(20, 16, 32);
  ShellOptions opt;
  opt.thickness = -1;
  EXPECT_THROW(make_shell_surfaces(scan, opt), ConfigError);
  opt = {};
  opt.voxel = 6;
  EXPECT_THROW(make_shell_surfaces(scan, opt), ConfigError);
}

}  // namespace
}  // namespace sherd
