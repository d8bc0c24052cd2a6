#include "sherd/report/assembly_svg.h"

#include <fmt/format.h>

#include <cmath>

#include "sherd/report/pattern_svg.h"

namespace sherd {
namespace {

//! Dots for the magnets, placed through the map ellipse pattern_svg drew (its
//! centre and radii fix the projection's offset and scale).
std::string magnet_dots(const std::string& svg, const AssemblySheet& sheet) {
  // Plain finds, not std::regex: libstdc++'s regex recurses per character and overflows on long
  // SVGs.
  auto number_after = [&](std::size_t from, const std::string& key, double& value) {
    const std::size_t at = svg.find(key, from);
    if (at == std::string::npos) return false;
    value = std::stod(svg.substr(at + key.size(), 32));
    return true;
  };
  const std::size_t e = svg.find("<ellipse ");
  double cx = 0, cy = 0, rx = 0;
  if (e == std::string::npos || !number_after(e, "cx=\"", cx) || !number_after(e, "cy=\"", cy) ||
      !number_after(e, "rx=\"", rx))
    return "";
  const double scale = rx / (2 * std::sqrt(2.0));
  std::string out =
      "<g class=\"magnets\" fill=\"#1a4fd6\" stroke=\"white\" stroke-width=\"0.6\">\n";
  for (const AssemblyPiece& p : sheet.pieces)
    for (const Vec3& d : p.magnets) {
      const auto [x, y] = hammer_projection(d);
      out += fmt::format("<circle cx=\"{:.2f}\" cy=\"{:.2f}\" r=\"3\"/>\n", cx + scale * x,
                         cy - scale * y);
    }
  return out + "</g>\n";
}

// Where the map's directions are on the artefact: up (+z, the top edge of the map) and the
// front (longitude 0, +x: the middle of the map, which the viewer shows first).
std::string orientation_marks(const std::string& svg) {
  const std::size_t e = svg.find("<ellipse ");
  auto number_after = [&](const std::string& key) {
    const std::size_t at = svg.find(key, e);
    return at == std::string::npos ? 0.0 : std::stod(svg.substr(at + key.size(), 32));
  };
  if (e == std::string::npos) return "";
  const double cx = number_after("cx=\""), cy = number_after("cy=\""), ry = number_after("ry=\"");
  return fmt::format(
      "<g class=\"orientation\" font-family=\"sans-serif\" font-size=\"11\" fill=\"#b35a00\" "
      "stroke=\"none\">\n"
      "<path d=\"M {0:.2f} {1:.2f} l -6 10 h 12 z\"/>\n"
      "<text x=\"{2:.2f}\" y=\"{3:.2f}\">up</text>\n"
      "<path d=\"M {6:.2f} {4:.2f} h 12 M {0:.2f} {7:.2f} v 12\" stroke=\"#b35a00\" "
      "stroke-width=\"1.5\"/>\n"
      "<text x=\"{0:.2f}\" y=\"{5:.2f}\" text-anchor=\"middle\">front</text>\n"
      "</g>\n",
      cx, cy - ry + 1, cx + 9, cy - ry + 11, cy, cy + 16, cx - 6, cy - 6);
}

std::string base_sentence(int base, bool fused) {
  if (base == 0) return "no base pieces: every piece holds to the core by its magnets";
  return fmt::format("{} base piece{} ({}), outlined in red", base, base == 1 ? "" : "s",
                     fused       ? "printed as part of the core"
                     : base == 1 ? "printed separately: glue it to the core first"
                                 : "printed separately: glue them to the core first");
}

}  // namespace

std::string polarity_rule() {
  return "Every magnet in a piece sits with its NORTH face out of the hole (towards the core); "
         "every magnet in the "
         "core sits with its SOUTH face out of the hole (towards the pieces). Mark each magnet's "
         "north face with a "
         "pen (a compass needle's south end points at it) before gluing. Then every piece attracts "
         "at every core "
         "position and no two pieces repel: a lost piece can be reprinted and fitted without "
         "sorting magnets.";
}

std::string assembly_html(const Pattern& pattern, const AssemblySheet& sheet) {
  const int count = static_cast<int>(pattern.fragments.size());
  SvgOptions opt;
  opt.width = sheet.map_width;
  int magnets = 0, base = 0;
  for (int i = 0; i < count; ++i) {
    const AssemblyPiece p =
        i < static_cast<int>(sheet.pieces.size()) ? sheet.pieces[i] : AssemblyPiece{};
    opt.highlight.push_back(p.base);
    opt.notes.push_back(!p.printed ? "no piece"
                        : p.base   ? "base"
                                   : fmt::format("{} mag.", p.magnets.size()));
    magnets += static_cast<int>(p.magnets.size());
    base += p.base ? 1 : 0;
  }
  std::string svg = pattern_svg(pattern, opt);
  const std::string dots = magnet_dots(svg, sheet);
  svg.insert(svg.rfind("</svg>"), dots + orientation_marks(svg));
  svg.erase(0, svg.find("<svg"));  // inline: no XML declaration
  std::string html = "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n";
  html += fmt::format("<title>{} — assembly sheet</title>\n", xml_escape(sheet.title));
  html +=
      "<style>body{font-family:sans-serif;margin:2em;max-width:60em}table{border-collapse:collapse}"
      "td,th{border:1px solid #999;padding:0.2em 0.6em;text-align:left}tr.base{background:#fde8e8}"
      ".rule{border:2px solid #1a4fd6;padding:0.6em;margin:1em 0}</style>\n</head>\n<body>\n";
  html += fmt::format("<h1>{} — assembly sheet</h1>\n", xml_escape(sheet.title));
  html += fmt::format(
      "<p>{} pieces of a {} pattern (seed {}); {}; {} magnet pairs, shown as blue dots. Each "
      "piece's number is engraved on its inner face.</p>\n",
      count, xml_escape(pattern.kind), pattern.seed, base_sentence(base, sheet.base_fused),
      magnets);
  html += "<figure>\n";
  html += svg;
  html +=
      "<figcaption>The map's top edge is the top of the artefact (up); its middle (front) "
      "is the side the exploded picture and viewer.html show first.</figcaption>\n</figure>\n";
  html += "<p class=\"rule\"><b>Polarity.</b> " + xml_escape(polarity_rule()) + "</p>\n";
  if (!sheet.exploded_picture.empty())
    html += fmt::format(
        "<figure><img src=\"{}\" alt=\"the puzzle exploded, seen from the front\" "
        "style=\"max-width:100%\"><figcaption>The puzzle exploded, seen from the front (the "
        "middle of the map); viewer.html turns it, and lets you play it.</figcaption></figure>\n",
        xml_escape(sheet.exploded_picture));
  bool thumbnails = false;
  for (const auto& t : sheet.thumbnails) thumbnails = thumbnails || !t.empty();
  html += "<table>\n<tr>";
  if (thumbnails) html += "<th>Picture</th>";
  html += "<th>Piece</th><th>Role</th><th>Magnets</th><th>Reprint</th><th>Note</th></tr>\n";
  for (int i = 0; i < count; ++i) {
    const AssemblyPiece p =
        i < static_cast<int>(sheet.pieces.size()) ? sheet.pieces[i] : AssemblyPiece{};
    const std::string name = piece_name(i, count), number = name.substr(6);
    const std::string thumb = i < static_cast<int>(sheet.thumbnails.size())
                                  ? sheet.thumbnails[static_cast<std::size_t>(i)]
                                  : "";
    const std::string picture = !thumbnails ? ""
                                : thumb.empty()
                                    ? "<td></td>"
                                    : fmt::format(
                                          "<td><img src=\"{}\" alt=\"piece {}\" width=\"100\" "
                                          "height=\"100\"></td>",
                                          xml_escape(thumb), number);
    html += fmt::format("<tr{}>{}<td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n",
                        p.base ? " class=\"base\"" : "", picture, number,
                        !p.printed ? "none (no material)"
                        : p.base   ? "base"
                                   : "magnets",
                        p.base || !p.printed ? "—" : std::to_string(p.magnets.size()),
                        p.printed ? "stl/" + name + ".stl" : "—", xml_escape(p.note));
  }
  html += "</table>\n</body>\n</html>\n";
  return html;
}

}  // namespace sherd
