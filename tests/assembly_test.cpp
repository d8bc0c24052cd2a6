#include <gtest/gtest.h>

#include "sherd/fracture/voronoi.h"
#include "sherd/report/assembly_svg.h"

namespace sherd {
namespace {

std::size_t count_of(const std::string& text, const std::string& word) {
  std::size_t n = 0;
  for (auto at = text.find(word); at != std::string::npos; at = text.find(word, at + 1)) ++n;
  return n;
}

TEST(AssemblySheet, MapTableBaseAndMagnets) {
  VoronoiOptions vo;
  vo.cells = 16;
  Pattern pattern = voronoi_pattern(vo, 3);
  AssemblySheet sheet;
  sheet.title = "Urn <test>";
  for (int i = 0; i < 16; ++i) {
    AssemblyPiece p;
    p.base = i < 7;
    if (!p.base)
      p.magnets.assign(static_cast<std::size_t>(1 + i % 3),
                       pattern.fragments[static_cast<std::size_t>(i)].site);
    sheet.pieces.push_back(p);
  }
  sheet.pieces[15].note = "room for only 2 of 3 magnets";
  const std::string html = assembly_html(pattern, sheet);
  EXPECT_NE(html.find("Urn &lt;test&gt;"), std::string::npos);
  EXPECT_EQ(count_of(html, "<tr class=\"base\">"), 7u);
  EXPECT_EQ(count_of(html, "class=\"fragment\""), 16u);
  EXPECT_EQ(count_of(html, "stroke=\"#b00\""), 7u);  // base pieces outlined
  int magnets = 0;
  for (const auto& p : sheet.pieces) magnets += static_cast<int>(p.magnets.size());
  EXPECT_EQ(count_of(html, "<circle "), static_cast<std::size_t>(magnets));
  EXPECT_NE(html.find("stl/piece_16.stl"), std::string::npos);
  EXPECT_NE(html.find("NORTH"), std::string::npos);
  EXPECT_NE(html.find("room for only 2 of 3"), std::string::npos);
  EXPECT_EQ(html.find("<?xml"), std::string::npos);
}

TEST(AssemblySheet, MagnetDotSitsWhereTheSiteNumberIs) {
  VoronoiOptions vo;
  vo.cells = 8;
  Pattern pattern = voronoi_pattern(vo, 5);
  AssemblySheet sheet;
  sheet.pieces.resize(8);
  sheet.pieces[2].magnets = {pattern.fragments[2].site};
  const std::string html = assembly_html(pattern, sheet);
  auto number_after = [&](std::size_t from, const std::string& key) {
    const std::size_t at = html.find(key, from);
    EXPECT_NE(at, std::string::npos) << key;
    return at == std::string::npos ? -1.0 : std::stod(html.substr(at + key.size(), 32));
  };
  const std::size_t dot = html.find("<circle ");
  const std::size_t label = html.rfind("<text ", html.find("dy=\"0.35em\">03<"));
  ASSERT_NE(dot, std::string::npos);
  ASSERT_NE(label, std::string::npos);
  EXPECT_NEAR(number_after(dot, "cx=\""), number_after(label, "x=\""), 0.02);
  EXPECT_NEAR(number_after(dot, "cy=\""), number_after(label, "y=\""), 0.02);
}

}  // namespace
}  // namespace sherd
