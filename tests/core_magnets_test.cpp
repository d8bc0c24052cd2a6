// core.scad / core_section_K.scad with magnet holes and fused base pieces (shell stage).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "sherd/mesh/measure.h"
#include "sherd/puzzle/magnets.h"
#include "sherd/puzzle/sector.h"
#include "sherd/scad/literals.h"
#include "sherd/scad/shell_scad.h"

namespace sherd {
namespace {

CoreLayout small_layout() {
  CoreLayout layout;
  layout.size = 300;
  layout.sites = {{{40, 0}}, {{40, 0}}, {{40, 0}}, {{40, 0}}};
  return layout;
}

TEST(CoreMagnets, HolesAndFusedPiecesReachCoreAndSections) {
  CoreLayout layout = small_layout();
  CoreOptions opt;
  CoreCuts cuts;
  const std::string plain = core_scad(ShellScadPaths{}, layout, cuts, opt);
  EXPECT_EQ(plain.find("holes"), std::string::npos);  // unchanged without magnets
  cuts.magnet_holes = {{{1, 0, 0}, 95, 100, 3.1}, {{0, 1, 0}, 94, 100, 3.1}};
  SectorOptions so;
  so.r_near = 10;
  SectorGeometry g = sector_geometry({{1, 0, -0.2}, {0, 1, -0.2}, {0, 0, -1}}, so);
  g.r_far = far_radius_for(g, 120);
  cuts.fused.push_back(sector_mesh(g));
  const std::string core = core_scad(ShellScadPaths{}, layout, cuts, opt);
  EXPECT_NE(core.find("holes = " + holes_scad(cuts.magnet_holes)), std::string::npos);
  EXPECT_NE(core.find("fused = [[[["), std::string::npos) << "one [points, faces] per fused sector";
  EXPECT_NE(core.find("outer = \"../mesh/outer.stl\""), std::string::npos);
  const std::string section = core_section_scad(1, ShellScadPaths{}, layout, cuts, opt);
  EXPECT_NE(section.find("holes = "), std::string::npos);
  EXPECT_NE(section.find("fused = "), std::string::npos);
  EXPECT_NE(section.find("sites = "), std::string::npos);
}

// A 2 mm cube around c, as a groove or fused solid.
TriMesh cube_at(Vec3 c) {
  TriMesh m;
  for (int k = 0; k < 8; ++k)
    m.vertices.push_back(c +
                         Vec3{(k & 1) ? 1.0 : -1.0, (k & 2) ? 1.0 : -1.0, (k & 4) ? 1.0 : -1.0});
  m.triangles = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                 {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  return m;
}

// The text a section names one groove by (an element of its grooves list).
std::string groove_text(const TriMesh& m) {
  const std::string list = solids_scad({m});
  return list.substr(1, list.size() - 2);
}

TEST(CoreMagnets, SectionsCutOnlyTheGroovesAndHolesThatReachThem) {
  CoreLayout layout = small_layout();
  layout.tiers = 2;
  layout.cuts = {TierCut{0, {{}, {}, {}, {}}}};
  CoreOptions opt;
  CoreCuts cuts;
  const double r = 80;
  auto at = [&](double degrees, double z) {
    const double a = degrees * std::numbers::pi / 180;
    return Vec3{r * std::cos(a), r * std::sin(a), z};
  };
  // Wedge k spans 90 k to 90 (k + 1) degrees; tier 0 lies below z = 0.
  const TriMesh in_0 = cube_at(at(45, -20)), in_1 = cube_at(at(135, -20));
  const TriMesh on_cut = cube_at(at(90, -20));    // straddles the cut between wedges 0 and 1
  const TriMesh axis = cube_at({0, 0, -20});      // around the spindle: every wedge
  const TriMesh high_3 = cube_at(at(315, 40));    // wedge 3, upper tier only
  const TriMesh on_tier = cube_at(at(200, 0.5));  // wedge 2, straddles the tier cut
  cuts.grooves = {in_0, in_1, on_cut, axis, high_3, on_tier};
  cuts.magnet_holes = {{{-1, -1, 0}, 95, 100, 3.1}};  // along 225 degrees: wedge 2
  cuts.magnet_holes[0].axis = normalized(cuts.magnet_holes[0].axis);
  auto section = [&](int k, int tier) {
    return core_section_scad(k, ShellScadPaths{}, layout, cuts, opt, tier);
  };
  auto has = [](const std::string& scad, const TriMesh& g) {
    return scad.find(groove_text(g)) != std::string::npos;
  };
  const std::string s0 = section(0, 0), s1 = section(1, 0), s2 = section(2, 0);
  const std::string s3 = section(3, 0), s3_up = section(3, 1), s2_up = section(2, 1);
  EXPECT_TRUE(has(s0, in_0) && has(s0, on_cut) && has(s0, axis));
  EXPECT_FALSE(has(s0, in_1) || has(s0, high_3) || has(s0, on_tier));
  EXPECT_TRUE(has(s1, in_1) && has(s1, on_cut) && has(s1, axis));
  EXPECT_FALSE(has(s1, in_0) || has(s1, high_3));
  EXPECT_TRUE(has(s2, on_tier) && has(s2_up, on_tier)) << "a groove across the tier cut is in both";
  EXPECT_FALSE(has(s3, high_3) || has(s3, on_tier));
  EXPECT_TRUE(has(s3_up, high_3) && !has(s3_up, in_0));
  // The hole reaches wedge 2 only (both tiers: it lies at z = 0).
  EXPECT_NE(s2.find("holes = "), std::string::npos);
  EXPECT_EQ(s0.find("holes = "), std::string::npos);
  EXPECT_EQ(s3.find("holes = "), std::string::npos);
  // The whole core keeps every cut.
  const std::string core = core_scad(ShellScadPaths{}, layout, cuts, opt);
  for (const TriMesh& g : cuts.grooves) EXPECT_TRUE(has(core, g));
}

}  // namespace
}  // namespace sherd
