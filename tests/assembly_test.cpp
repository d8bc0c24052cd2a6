#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "sherd/fracture/voronoi.h"
#include "sherd/report/assembly_svg.h"
#include "sherd/report/pattern_svg.h"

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

TEST(AssemblySheet, MagnetDotSitsWhereItsDirectionIsOnTheMap) {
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
  // The map ellipse fixes the Hammer projection's centre and scale (x^2/8 + y^2/2 <= 1).
  const std::size_t e = html.find("<ellipse ");
  const double cx = number_after(e, "cx=\""), cy = number_after(e, "cy=\"");
  const double scale = number_after(e, "rx=\"") / (2 * std::sqrt(2.0));
  const auto [x, y] = hammer_projection(pattern.fragments[2].site);
  const std::size_t dot = html.find("<circle ");
  ASSERT_NE(dot, std::string::npos);
  EXPECT_NEAR(number_after(dot, "cx=\""), cx + scale * x, 0.02);
  EXPECT_NEAR(number_after(dot, "cy=\""), cy - scale * y, 0.02);
}

TEST(AssemblySheet, WordingFitsTheNumberOfBasePiecesAndShowsPictures) {
  VoronoiOptions vo;
  vo.cells = 6;
  const Pattern pattern = voronoi_pattern(vo, 2);
  AssemblySheet sheet;
  sheet.pieces.resize(6);
  std::string html = assembly_html(pattern, sheet);
  EXPECT_EQ(html.find("0 base pieces"), std::string::npos);
  EXPECT_EQ(html.find("glue them"), std::string::npos);
  EXPECT_NE(html.find("no base pieces"), std::string::npos);
  EXPECT_EQ(html.find("<img "), std::string::npos);  // no pictures rendered: none shown
  sheet.pieces[0].base = true;
  html = assembly_html(pattern, sheet);
  EXPECT_NE(html.find("1 base piece ("), std::string::npos);
  EXPECT_NE(html.find("glue it to the core"), std::string::npos);
  sheet.pieces[1].base = true;
  sheet.base_fused = true;
  html = assembly_html(pattern, sheet);
  EXPECT_NE(html.find("2 base pieces (printed as part of the core)"), std::string::npos);
  sheet.exploded_picture = "pictures/exploded.png";
  sheet.thumbnails = {"pictures/piece_1.png", "", "pictures/piece_3.png"};
  html = assembly_html(pattern, sheet);
  EXPECT_NE(html.find("<img src=\"pictures/exploded.png\""), std::string::npos);
  EXPECT_EQ(count_of(html, "<img src=\"pictures/piece_"), 2u);
  EXPECT_NE(html.find("<th>Picture</th>"), std::string::npos);
  EXPECT_NE(html.find("up</text>"), std::string::npos);  // the orientation marks
  EXPECT_NE(html.find("front</text>"), std::string::npos);
}

// Every number label's box, as the map draws it: (x, y) of its text and its font size.
struct MapLabel {
  double x, y;
  std::string text;
};
std::vector<MapLabel> map_labels(const std::string& svg) {
  std::vector<MapLabel> out;
  const std::string key = "dy=\"0.35em\">";
  for (auto at = svg.find(key); at != std::string::npos; at = svg.find(key, at + 1)) {
    const std::size_t start = svg.rfind("<text ", at);
    const std::string tag = svg.substr(start, at - start);
    if (tag.find("font-size") != std::string::npos) continue;  // a note under a number
    const auto xa = tag.find("x=\"") + 3, ya = tag.find("y=\"") + 3;
    const std::size_t end = svg.find('<', at);
    out.push_back({std::stod(tag.substr(xa)), std::stod(tag.substr(ya)),
                   svg.substr(at + key.size(), end - at - key.size())});
  }
  return out;
}

TEST(PatternMap, NumberLabelsNeitherOverlapNorLeaveThePicture) {
  for (int cells : {16, 40}) {
    for (std::uint64_t seed = 1; seed <= 5; ++seed) {
      VoronoiOptions vo;
      vo.cells = cells;
      const Pattern pattern = voronoi_pattern(vo, seed);
      SvgOptions opt;
      for (int i = 0; i < cells; ++i) opt.notes.push_back("4 mag.");
      const std::string svg = pattern_svg(pattern, opt);
      const double width = std::stod(svg.substr(svg.find("width=\"") + 7));
      const double height = std::stod(svg.substr(svg.find("height=\"") + 8));
      const double font =
          std::stod(svg.substr(svg.find("font-size=\"", svg.find("<g font-family")) + 11));
      const std::vector<MapLabel> labels = map_labels(svg);
      ASSERT_EQ(labels.size(), static_cast<std::size_t>(cells));
      for (std::size_t a = 0; a < labels.size(); ++a) {
        const MapLabel& l = labels[a];
        EXPECT_GE(l.x - font * 0.6, 0) << l.text;
        EXPECT_LE(l.x + font * 0.6, width) << l.text;
        EXPECT_GE(l.y - font * 0.5, 0) << l.text;
        EXPECT_LE(l.y + font * 0.5, height) << l.text;
        for (std::size_t b = a + 1; b < labels.size(); ++b) {
          const MapLabel& m = labels[b];
          // Two numbers (two digits each) closer than a digit's height and a number's width
          // overlap.
          EXPECT_FALSE(std::abs(l.x - m.x) < 1.2 * font && std::abs(l.y - m.y) < 0.9 * font)
              << cells << " cells, seed " << seed << ": " << l.text << " and " << m.text;
        }
      }
    }
  }
}

}  // namespace
}  // namespace sherd
