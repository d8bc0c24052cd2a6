#include "sherd/scad/escape.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "sherd/base/errors.h"
#include "sherd/scad/literals.h"
#include "temp_dir.h"

namespace sherd {
namespace {

namespace fs = std::filesystem;

TEST(ScadStringLiteral, EscapesQuotesBackslashesAndControls) {
  EXPECT_EQ(scad_string_literal("../mesh/shell.stl"), "\"../mesh/shell.stl\"");
  EXPECT_EQ(scad_string_literal("a \"b\" c\\d"), "\"a \\\"b\\\" c\\\\d\"");
  EXPECT_EQ(scad_string_literal("t\tn\nr\r"), "\"t\\tn\\nr\\r\"");
  EXPECT_EQ(scad_string_literal(std::string("\x01\x1f\x7f", 3)), "\"\\x01\\x1f\\x7f\"");
}

TEST(ScadStringLiteral, PassesUtf8Through) {
  EXPECT_EQ(scad_string_literal("Saltdean urne \xc3\xa9t\xc3\xa9 \xe2\x82\xac \xf0\x9f\x8f\xba"),
            "\"Saltdean urne \xc3\xa9t\xc3\xa9 \xe2\x82\xac \xf0\x9f\x8f\xba\"");
}

TEST(ScadStringLiteral, RejectsInvalidUtf8) {
  EXPECT_THROW(scad_string_literal("bad \xff byte"), OutputError);
  EXPECT_THROW(scad_string_literal("overlong \xc0\xaf"), OutputError);
  EXPECT_THROW(scad_string_literal("cut \xe2\x82"), OutputError);
  EXPECT_THROW(scad_string_literal(std::string("nul\0x", 5)), OutputError);
}

TEST(ScadNumber, NineSignificantDigits) {
  EXPECT_EQ(scad_number(0.1234567891234), "0.123456789");
  EXPECT_EQ(scad_number(-0.0), "0");
  EXPECT_EQ(scad_number(150), "150");
  EXPECT_THROW(scad_number(std::nan("")), OutputError);
  EXPECT_EQ(scad_number(0.1234567891234, 11), "0.12345678912");
  EXPECT_EQ(scad_number(3e-13, 11), "0");
}

void write_cube_stl(const fs::path& path) {
  std::ofstream out(path);
  out << "solid cube\n";
  const int f[12][3] = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                        {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  for (const auto& t : f) {
    out << "facet normal 0 0 0\nouter loop\n";
    for (int v : t)
      out << "vertex " << (v & 1) << " " << ((v >> 1) & 1) << " " << ((v >> 2) & 1) << "\n";
    out << "endloop\nendfacet\n";
  }
  out << "endsolid cube\n";
}

TEST(ScadStringLiteral, OpenScadImportsAnAwkwardPath) {
  const char* openscad = "/usr/bin/openscad";
  if (!fs::exists(openscad)) GTEST_SKIP() << "no /usr/bin/openscad (Debian package openscad)";
  const fs::path dir = test::fresh_dir("escape");
  // A space, a double quote, a backslash, a tab, a single quote and non-ASCII letters.
  const fs::path sub = dir / "m\xc3\xa9sh \"urn\" a\\b\tc 'd' \xce\xa9";
  fs::create_directories(sub);
  const fs::path stl = sub / "sh\xc3\xa9ll \"1\".stl";
  write_cube_stl(stl);
  const fs::path scad = dir / "import.scad";
  std::ofstream(scad) << "import(" << scad_string_literal(stl.string()) << ");\n";
  const fs::path out = dir / "out.stl";
  const std::string cmd = std::string(openscad) + " -o '" + out.string() + "' '" + scad.string() +
                          "' > '" + (dir / "log.txt").string() + "' 2>&1";
  const int rc = std::system(cmd.c_str());
  std::ifstream log(dir / "log.txt");
  const std::string log_text((std::istreambuf_iterator<char>(log)),
                             std::istreambuf_iterator<char>());
  EXPECT_EQ(rc, 0) << log_text;
  ASSERT_TRUE(fs::exists(out)) << log_text;
  EXPECT_GT(fs::file_size(out), 100u) << log_text;
  EXPECT_EQ(log_text.find("WARNING"), std::string::npos) << log_text;
}

TEST(ScadLiterals, HolesListAxisRadiiAndRadius) {
  EXPECT_EQ(holes_scad({{{0, 0, 1}, 98.5, 104.3, 3.1}}),
            "[[[0, 0, 1], 98.5, 104.3, 3.1, [0, 0, 0]]]");
  EXPECT_EQ(holes_scad({{{1, 0, 0}, 98.5, 104.3, 3.1, {0, 2.5, -1}}}, "magnet_hole_r", 3.1),
            "[[[1, 0, 0], 98.5, 104.3, magnet_hole_r, [0, 2.5, -1]]]");
  EXPECT_EQ(holes_scad({}), "[]");
}

TEST(ScadLiterals, SolidsReverseTheirFacesForOpenScad) {
  TriMesh t;
  t.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  t.triangles = {{0, 1, 2}};
  EXPECT_EQ(solids_scad({t}), "[[[[0, 0, 0], [1, 0, 0], [0, 1, 0]], [[0, 2, 1]]]]");
  EXPECT_EQ(solids_scad({}), "[]");
}

}  // namespace
}  // namespace sherd
