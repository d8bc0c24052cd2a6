// Shell, core and core sections rendered by Debian's OpenSCAD (CGAL) from the
// emitted .scad, checked by volume, watertightness and the spindle hole.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>

#include "shell_fixtures.h"
#include "sherd/base/errors.h"
#include "sherd/mesh/measure.h"
#include "sherd/mesh/raycast.h"
#include "sherd/mesh/read_mesh.h"
#include "sherd/mesh/topology.h"
#include "sherd/scad/emit.h"
#include "sherd/scad/shell_scad.h"
#include "sherd/shell/core_layout.h"
#include "sherd/shell/shell.h"
#include "temp_dir.h"

namespace sherd {
namespace {

namespace fs = std::filesystem;
const char* kOpenscad = "/usr/bin/openscad";

// A scratch output folder with mesh/ and scad/ like sherd's, holding the surfaces and the library.
class Rendered {
 public:
  Rendered(const std::string& name, const ShellSurfaces& s)
      : tmp_("core-" + name), dir_(tmp_.path()) {
    fs::create_directories(dir_ / "mesh");
    fs::create_directories(dir_ / "scad");
    write_stl(s.outer, dir_ / "mesh/outer.stl");
    write_stl(s.inner, dir_ / "mesh/inner.stl");
    write_stl(s.core, dir_ / "mesh/core_surface.stl");
    write("shell_lib", shell_library_scad());
    write("puzzle", puzzle_library_scad());
  }
  void write(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / "scad" / (name + ".scad")) << text;
  }
  //! Renders scad/<name>.scad to a welded mesh; fails the test on an OpenSCAD error.
  TriMesh render(const std::string& name, const std::string& text) {
    write(name, text);
    fs::path out = dir_ / (name + ".stl");
    std::string cmd = std::string(kOpenscad) + " -q -o '" + out.string() + "' '" +
                      (dir_ / "scad" / (name + ".scad")).string() + "' 2>'" +
                      (dir_ / (name + ".log")).string() + "'";
    int rc = std::system(cmd.c_str());
    EXPECT_EQ(rc, 0) << name << ".scad failed; see " << (dir_ / (name + ".log"));
    return rc == 0 ? read_mesh(out) : TriMesh{};
  }

 private:
  test::TempDir tmp_;
  fs::path dir_;
};

void expect_closed(const TriMesh& m, const char* what) {
  TopologyReport r = analyze(m);
  EXPECT_TRUE(r.closed() && r.consistently_oriented) << what << ": " << r.summary();
}

bool axis_is_clear(const TriMesh& m) {
  Box b = bounding_box(m);
  Bvh bvh = build_bvh(m);
  return ray_hits(bvh, {0, 0, b.min.z - 10}, {0, 0, 1}).empty();
}

#define REQUIRE_OPENSCAD()    \
  if (!fs::exists(kOpenscad)) \
  GTEST_SKIP() << kOpenscad << " not installed (Debian package openscad)"

TEST(Core, SphereShellCoreAndGapAddUpToTheArtefact) {
  REQUIRE_OPENSCAD();
  ShellOptions opt;
  opt.thickness = 6;
  opt.voxel = 1.5;
  ShellSurfaces s = make_shell_surfaces(testing::uv_sphere(30, 24, 48), opt);
  Rendered r("sphere", s);
  ShellScadPaths paths;
  TriMesh shell = r.render("shell", shell_scad(paths));
  expect_closed(shell, "shell");
  CoreOptions co;
  co.spindle_diameter = 0;
  CoreLayout layout = core_layout(s, co);
  TriMesh core = r.render("core_solid", core_scad(paths, layout, {}, co));
  expect_closed(core, "core");
  double artefact = signed_volume(s.outer);
  double gap = signed_volume(s.inner) - signed_volume(s.core);
  EXPECT_GT(gap, 0);
  EXPECT_NEAR(signed_volume(shell) + signed_volume(core) + gap, artefact, 0.005 * artefact);

  co.spindle_diameter = 8;
  TriMesh holed = r.render("core", core_scad(paths, layout, {}, co));
  expect_closed(holed, "core with spindle hole");
  EXPECT_TRUE(axis_is_clear(holed)) << "the spindle hole does not go all the way through";
  EXPECT_FALSE(axis_is_clear(core));
  double removed = signed_volume(core) - signed_volume(holed);
  double chord = bounding_box(s.core).size().z;
  EXPECT_NEAR(removed, std::numbers::pi * 16 * chord, 0.05 * std::numbers::pi * 16 * chord);
}

TEST(Core, SectionsLieFlatAndAddUpToTheCore) {
  REQUIRE_OPENSCAD();
  ShellOptions opt;
  opt.thickness = 6;
  opt.voxel = 3;
  ShellSurfaces s = make_shell_surfaces(testing::uv_sphere(40, 24, 48), opt);
  Rendered r("sections", s);
  ShellScadPaths paths;
  CoreOptions co;
  co.spindle_diameter = 6;
  co.pin_diameter = 4;
  co.pin_length = 10;
  CoreLayout layout = core_layout(s, co);
  ASSERT_EQ(layout.sites.size(), 4u);
  std::size_t pins = 0;
  for (const auto& face : layout.sites) {
    EXPECT_EQ(face.size(), 2u);
    pins += face.size();
  }
  double core = signed_volume(r.render("core", core_scad(paths, layout, {}, co)));
  double sum = 0;
  for (int k = 0; k < co.sections; ++k) {
    TriMesh sec =
        r.render("core_section_" + std::to_string(k), core_section_scad(k, paths, layout, {}, co));
    expect_closed(sec, "core section");
    Box b = bounding_box(sec);
    EXPECT_NEAR(b.min.z, 0, 1e-3) << "section " << k << " does not lie on z = 0";
    sum += signed_volume(sec);
  }
  // Each pin hole is a cylinder of 24 sides, split between two sections.
  double hole = 0.5 * 24 * std::sin(2 * std::numbers::pi / 24) * 4 * co.pin_length;
  EXPECT_NEAR(sum + static_cast<double>(pins) * hole, core, 0.005 * core);
}

// A core too tall for the bed: each wedge is cut across into tiers that fit it,
// the cut keeps clear of a magnet hole lying across its equal-tier height, every
// tier is pinned to the next, and the printed tiers add up to the core.
TEST(Core, TallCoreSplitsIntoTiersThatFitTheBed) {
  REQUIRE_OPENSCAD();
  ShellOptions opt;
  opt.thickness = 6;
  opt.voxel = 3;
  ShellSurfaces s = make_shell_surfaces(testing::uv_sphere(40, 24, 48), opt);
  ShellScadPaths paths;
  CoreOptions co;
  co.spindle_diameter = 6;
  co.pin_diameter = 4;
  co.pin_length = 10;
  // The core is ~67 mm across: a quarter of it lying flat needs 2 tiers (each up to 1.25
  // times half the core's height, its cut moved to keep clear of the hole).
  co.bed = {40, 40, 48};
  co.bed_margin = 0;
  EXPECT_EQ(fitting_tiers(s.core, co, std::nullopt), 2);
  co.tiers = 0;  // auto
  CoreLayout layout = core_layout(s, co);
  ASSERT_EQ(layout.tiers, 2);
  EXPECT_EQ(core_layout(s,
                        [&] {
                          CoreOptions wide = co;
                          wide.bed = {250, 210, 210};
                          return wide;
                        }())
                .tiers,
            1);
  const double nominal = (layout.z_min + layout.z_max) / 2;
  // A magnet hole of the core's face, lying across the middle height.
  const Keepout hole{{28, 0, nominal - 0.5}, {33, 0, nominal + 1}, 1.5};
  std::vector<std::string> notes;
  layout.cuts = core_tier_cuts(s.core, layout, co, {hole}, notes);
  EXPECT_TRUE(notes.empty()) << notes.front();
  ASSERT_EQ(layout.cuts.size(), 1u);
  const TierCut& cut = layout.cuts[0];
  EXPECT_GE(std::min(std::abs(cut.z - hole.a.z), std::abs(cut.z - hole.b.z)),
            hole.radius + co.pin_skin - 1e-9)
      << "the tier cut at z = " << cut.z << " runs through the magnet hole";
  EXPECT_LE(std::abs(cut.z - nominal), (layout.z_max - layout.z_min) / 2 * kTierCutShift + 1e-9);
  ASSERT_EQ(cut.sites.size(), 4u);
  std::size_t cut_pins = 0;
  for (int k = 0; k < 4; ++k) {
    EXPECT_FALSE(cut.sites[static_cast<std::size_t>(k)].empty()) << "wedge " << k << " unpinned";
    for (const auto& xy : cut.sites[static_cast<std::size_t>(k)]) {
      double a = std::atan2(xy[1], xy[0]);
      if (a < 0) a += 2 * std::numbers::pi;
      EXPECT_GT(a, k * std::numbers::pi / 2) << "a pin of wedge " << k << " outside it";
      EXPECT_LT(a, (k + 1) * std::numbers::pi / 2) << "a pin of wedge " << k << " outside it";
    }
    cut_pins += cut.sites[static_cast<std::size_t>(k)].size();
  }
  Rendered r("tiers", s);
  double core = signed_volume(r.render("core", core_scad(paths, layout, {}, co)));
  double sum = 0;
  for (int t = 0; t < 2; ++t)
    for (int k = 0; k < co.sections; ++k) {
      const std::string name = "core_section_" + std::to_string(t * co.sections + k + 1);
      TriMesh sec = r.render(name, core_section_scad(k, paths, layout, {}, co, t));
      expect_closed(sec, name.c_str());
      Vec3 size = bounding_box(sec).size();
      std::array<double, 3> dims{size.x, size.y, size.z};
      std::sort(dims.begin(), dims.end());
      EXPECT_TRUE(dims[0] <= 40 && dims[1] <= 40 && dims[2] <= 48)
          << name << " (" << dims[0] << " x " << dims[1] << " x " << dims[2]
          << " mm) does not fit the 40 x 40 x 48 mm bed";
      sum += signed_volume(sec);
    }
  std::size_t face_pins = 0;
  for (const auto& face : layout.sites) face_pins += face.size();
  // Each pin hole is a cylinder of 24 sides, split between two sections.
  double hole_volume = 0.5 * 24 * std::sin(2 * std::numbers::pi / 24) * 4 * co.pin_length;
  EXPECT_NEAR(sum + static_cast<double>(face_pins + cut_pins) * hole_volume, core, 0.005 * core);
}

TEST(Core, OpenUrnShellIsOpenAndTheCoreFillsToTheRim) {
  REQUIRE_OPENSCAD();
  UrnProfile profile = read_urn_profile(SHERD_SOURCE_DIR "/examples/saltdean-urn/profile.json");
  ShellOptions opt;
  opt.voxel = 4;
  ShellSurfaces s = make_shell_surfaces(testing::urn_outer_surface(profile, 48, 1), opt);
  Rendered r("urn", s);
  ShellScadPaths paths;
  TriMesh shell = r.render("shell", shell_scad(paths));
  expect_closed(shell, "shell");
  TriMesh overlap = r.render(
      "overlap",
      "intersection() { import(\"../mesh/outer.stl\"); import(\"../mesh/inner.stl\"); }\n");
  double artefact = signed_volume(s.outer);
  EXPECT_NEAR(signed_volume(shell) + signed_volume(overlap), artefact, 0.005 * artefact);
  // The mouth is open: a ray down the axis from above meets the shell only at the floor.
  Bvh shell_bvh = build_bvh(shell);
  auto hits = ray_hits(shell_bvh, {0, 0, profile.height() + 50}, {0, 0, -1});
  ASSERT_FALSE(hits.empty());
  EXPECT_GT(hits.front(), 50 + profile.height() - opt.thickness - 2 * opt.voxel - 1);

  CoreOptions co;
  CoreLayout layout = core_layout(s, co);
  TriMesh core = r.render("core", core_scad(paths, layout, {}, co));
  expect_closed(core, "core");
  EXPECT_NEAR(bounding_box(core).max.z, profile.height(), 1e-3)
      << "the core must fill the cavity up to the rim";
  EXPECT_TRUE(axis_is_clear(core));
  EXPECT_LT(signed_volume(core), signed_volume(overlap));
}

TEST(Core, BadSectionOptionsAreConfigErrors) {
  ShellOptions opt;
  opt.thickness = 5;
  opt.voxel = 2;
  ShellSurfaces s = make_shell_surfaces(testing::uv_sphere(30, 16, 32), opt);
  CoreOptions co;
  co.sections = 1;
  EXPECT_THROW(core_layout(s, co), ConfigError);
  co = {};
  co.pin_length =
      100;  // no room for such pins: the sections go without (they align on the spindle)
  for (const auto& face : core_layout(s, co).sites) EXPECT_TRUE(face.empty());
  co = {};
  co.spindle_diameter = 6;
  CoreLayout layout = core_layout(s, co);
  EXPECT_THROW(core_section_scad(4, ShellScadPaths{}, layout, {}, co), ConfigError);
}

}  // namespace
}  // namespace sherd
