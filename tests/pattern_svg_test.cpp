#include "sherd/report/pattern_svg.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <sstream>

#include "sherd/fracture/sphere.h"
#include "sherd/fracture/voronoi.h"

namespace sherd {
namespace {

constexpr double kPi = std::numbers::pi;

Vec3 from_lon_lat(double lon, double lat) {
  return {std::cos(lat) * std::cos(lon), std::cos(lat) * std::sin(lon), std::sin(lat)};
}

// Signed shoelace area of an SVG path made of "M x,y x,y ... Z" rings.
double path_area(const std::string& d) {
  double total = 0;
  std::vector<std::pair<double, double>> ring;
  auto close = [&] {
    for (std::size_t i = 0; i < ring.size(); ++i) {
      const auto& p = ring[i];
      const auto& q = ring[(i + 1) % ring.size()];
      total += (p.first * q.second - q.first * p.second) / 2;
    }
    ring.clear();
  };
  std::istringstream in(d);
  std::string tok;
  while (in >> tok) {
    if (tok == "M") continue;
    if (tok == "Z") {
      close();
      continue;
    }
    const auto comma = tok.find(',');
    EXPECT_NE(comma, std::string::npos) << tok;
    ring.push_back({std::stod(tok.substr(0, comma)), std::stod(tok.substr(comma + 1))});
  }
  close();
  return total;
}

// Well-formedness: every tag closes in order, one root <svg>, no raw '<'
// or '&' in text or attributes. (A scanner: std::regex recurses per character
// and overflows the stack on long path data.)
void expect_well_formed(const std::string& svg) {
  std::vector<std::string> open;
  int roots = 0;
  std::size_t pos = 0;
  while (true) {
    const std::size_t lt = svg.find('<', pos);
    const std::string text =
        svg.substr(pos, lt == std::string::npos ? std::string::npos : lt - pos);
    for (std::size_t amp = text.find('&'); amp != std::string::npos;
         amp = text.find('&', amp + 1)) {
      const std::string entity = text.substr(amp, text.find(';', amp) - amp + 1);
      EXPECT_TRUE(entity == "&amp;" || entity == "&lt;" || entity == "&gt;" || entity == "&quot;" ||
                  entity == "&apos;")
          << entity;
    }
    if (lt == std::string::npos) break;
    const std::size_t gt = svg.find('>', lt);
    ASSERT_NE(gt, std::string::npos);
    const std::string tag = svg.substr(lt + 1, gt - lt - 1);
    ASSERT_EQ(tag.find('<'), std::string::npos) << "'<' inside a tag";
    ASSERT_EQ(std::count(tag.begin(), tag.end(), '"') % 2, 0)
        << "unbalanced quotes in <" << tag.substr(0, 40);
    pos = gt + 1;
    if (tag.front() == '?') continue;
    const bool closing = tag.front() == '/', self_closing = tag.back() == '/';
    const std::size_t name_begin = closing ? 1 : 0;
    const std::string name =
        tag.substr(name_begin, tag.find_first_of(" /", name_begin) - name_begin);
    if (closing) {
      ASSERT_FALSE(open.empty()) << "stray </" << name << ">";
      ASSERT_EQ(open.back(), name);
      open.pop_back();
    } else if (!self_closing) {
      if (open.empty()) ++roots;
      open.push_back(name);
    }
  }
  EXPECT_TRUE(open.empty());
  EXPECT_EQ(roots, 1);
}

// The value of attribute `name` in the first tag at or after pos.
std::string attribute(const std::string& svg, std::size_t pos, const std::string& name) {
  const std::size_t a = svg.find(" " + name + "=\"", pos);
  if (a == std::string::npos || a > svg.find('>', pos)) return "";
  const std::size_t begin = a + name.size() + 3;
  return svg.substr(begin, svg.find('"', begin) - begin);
}

// Map area of each fragment (by data-piece) from the SVG, in units of the
// map's own area / 4 pi, i.e. comparable with spherical areas.
std::map<std::string, double> fragment_areas(const std::string& svg) {
  const std::size_t ellipse = svg.find("<ellipse ");
  EXPECT_NE(ellipse, std::string::npos);
  const double scale = std::stod(attribute(svg, ellipse, "rx")) / (2 * std::sqrt(2.0));
  std::map<std::string, double> areas;
  const std::string marker = "<path class=\"fragment\"";
  for (std::size_t p = svg.find(marker); p != std::string::npos; p = svg.find(marker, p + 1))
    areas[attribute(svg, p, "data-piece")] =
        std::abs(path_area(attribute(svg, p, "d"))) / (scale * scale);
  return areas;
}

void expect_areas_match(const Pattern& p, double rel_tol) {
  const std::string svg = pattern_svg(p);
  expect_well_formed(svg);
  EXPECT_EQ(svg.find("nan"), std::string::npos);
  const auto areas = fragment_areas(svg);
  ASSERT_EQ(areas.size(), p.fragments.size());
  for (int i = 0; i < static_cast<int>(p.fragments.size()); ++i) {
    const std::string label = piece_name(i, static_cast<int>(p.fragments.size())).substr(6);
    const double expected = spherical_polygon_area(p.fragments[i].outline);
    EXPECT_NEAR(areas.at(label), expected, rel_tol * expected + 1e-4) << "piece " << label;
  }
}

Pattern two_piece(std::vector<Vec3> outline) {
  Pattern p;
  p.kind = "test";
  Fragment a, b;
  a.outline = outline;
  a.site = normalized(outline[0] + outline[1] + outline[2]);
  std::reverse(outline.begin(), outline.end());
  b.outline = outline;
  b.site = -a.site;
  a.neighbours = {1};
  b.neighbours = {0};
  p.fragments = {a, b};
  return p;
}

TEST(PatternSvg, PolarCapAndItsComplementHaveTheirAreas) {
  std::vector<Vec3> cap;
  for (int k = 0; k < 7; ++k) cap.push_back(from_lon_lat(0.3 + 2 * kPi * k / 7, 1.0));
  expect_areas_match(two_piece(cap), 0.02);
}

TEST(PatternSvg, FragmentAcrossTheSeamHasItsArea) {
  // A square centred on longitude 180 degrees, straddling the seam.
  std::vector<Vec3> square{from_lon_lat(kPi - 0.4, -0.3), from_lon_lat(kPi + 0.4, -0.3),
                           from_lon_lat(kPi + 0.4, 0.3), from_lon_lat(kPi - 0.4, 0.3)};
  expect_areas_match(two_piece(square), 0.02);
  // And one that also covers the south pole while crossing the seam twice.
  std::vector<Vec3> south{from_lon_lat(2.0, -0.2), from_lon_lat(-2.5, -0.1),
                          from_lon_lat(-1.0, -1.2), from_lon_lat(0.5, -1.3)};
  expect_areas_match(two_piece(south), 0.02);
}

TEST(PatternSvg, ComplementOfAnInlandFragmentIsTheMapWithAHole) {
  // The second piece is everything but a square at longitude 0: on the map a
  // clockwise ring that never meets the seam.
  std::vector<Vec3> square{from_lon_lat(-0.4, -0.3), from_lon_lat(0.4, -0.3),
                           from_lon_lat(0.4, 0.3), from_lon_lat(-0.4, 0.3)};
  expect_areas_match(two_piece(square), 0.02);
}

TEST(PatternSvg, VoronoiPatternsHaveTheirAreas) {
  for (int cells : {2, 3, 16, 100}) {
    for (std::uint64_t seed : {1u, 2u, 3u}) {
      VoronoiOptions opt;
      opt.cells = cells;
      opt.rotation = "random";
      SCOPED_TRACE(testing::Message() << cells << " cells, seed " << seed);
      expect_areas_match(voronoi_pattern(opt, seed), 0.03);
    }
  }
}

TEST(PatternSvg, TitleNotesAndHighlightsAreEscapedAndDrawn) {
  VoronoiOptions opt;
  opt.cells = 16;
  SvgOptions svg_opt;
  svg_opt.title = "Urn <A&B> \"test\"";
  svg_opt.notes.assign(16, "");
  svg_opt.notes[3] = "base & magnets";
  svg_opt.highlight.assign(16, false);
  svg_opt.highlight[3] = true;
  const std::string svg = pattern_svg(voronoi_pattern(opt, 8), svg_opt);
  expect_well_formed(svg);
  EXPECT_NE(svg.find("Urn &lt;A&amp;B&gt; &quot;test&quot;"), std::string::npos);
  EXPECT_NE(svg.find("base &amp; magnets"), std::string::npos);
  EXPECT_NE(svg.find(">16</text>"), std::string::npos);
  EXPECT_NE(svg.find("stroke=\"#b00\""), std::string::npos);
}

TEST(PatternSvg, HammerProjectionIsEqualAreaOnKnownPoints) {
  const auto [x0, y0] = hammer_projection({1, 0, 0});
  EXPECT_NEAR(x0, 0, 1e-15);
  EXPECT_NEAR(y0, 0, 1e-15);
  const auto [xn, yn] = hammer_projection({0, 0, 1});
  EXPECT_NEAR(xn, 0, 1e-15);
  EXPECT_NEAR(yn, std::sqrt(2.0), 1e-15);
  const auto [xe, ye] = hammer_projection({-1, 1e-300, 0});
  EXPECT_NEAR(xe, 2 * std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(ye, 0, 1e-15);
}

}  // namespace
}  // namespace sherd
