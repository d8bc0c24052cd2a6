// core.scad / core_section_K.scad with magnet holes and fused base pieces (shell stage).
#include <gtest/gtest.h>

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

}  // namespace
}  // namespace sherd
