#include "sherd/report/contact_sheet.h"

#include <fmt/format.h>

#include <cstdlib>

#include "sherd/report/pattern_svg.h"

namespace sherd {
namespace {

std::string escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '&')
      out += "&amp;";
    else if (c == '<')
      out += "&lt;";
    else if (c == '>')
      out += "&gt;";
    else if (c == '"')
      out += "&quot;";
    else
      out += c;
  }
  return out;
}

// Index of the piece a reason names ("piece_03: ..."), or -1.
int reason_piece(const std::string& reason) {
  if (reason.rfind("piece_", 0) != 0) return -1;
  return std::atoi(reason.c_str() + 6) - 1;
}

}  // namespace

std::string contact_sheet(const SearchResult& r, const PatternFactory& factory,
                          const ContactSheetOptions& o) {
  std::vector<int> shown;
  for (int idx : r.ranking)
    if (r.candidates[idx].metrics.pass && static_cast<int>(shown.size()) < o.top)
      shown.push_back(idx);
  int rejected = 0;
  for (int idx : r.ranking)
    if (!r.candidates[idx].metrics.pass && rejected < o.rejected) shown.push_back(idx), ++rejected;
  const int cols = std::max(1, o.columns);
  const double w = o.tile_width, caption = 48, top = o.title.empty() ? 10 : 40;
  const double map_h = 24 + (w - 24) / 2;  // pattern_svg's height without a title
  std::string tiles;
  for (std::size_t k = 0; k < shown.size(); ++k) {
    const Candidate& c = r.candidates[shown[k]];
    const double x = static_cast<double>(k % cols) * (w + 10) + 10;
    double y = top + static_cast<double>(k / cols) * (map_h + caption + 10);
    std::string map;
    if (c.error.empty()) {
      Pattern p = rotated(factory(c.seed), c.rotation);
      SvgOptions svg;
      svg.width = w;
      svg.highlight.assign(p.fragments.size(), false);
      for (const auto& why : c.metrics.reasons) {
        int i = reason_piece(why);
        if (i >= 0 && i < static_cast<int>(p.fragments.size())) svg.highlight[i] = true;
      }
      for (const auto& piece : c.metrics.pieces)
        svg.notes.push_back(piece.empty ? "empty" : fmt::format("{:.0f}", piece.size_across));
      map = pattern_svg(p, svg);
      map = map.substr(map.find("<svg"));
      map.replace(0, 4, fmt::format("<svg x=\"{:.1f}\" y=\"{:.1f}\"", x, y));
    }
    std::string line1 = fmt::format("#{} seed {} rotation {} - score {:.3f}", c.rank, c.seed,
                                    c.rotation_index, c.metrics.score);
    std::string line2 =
        c.metrics.pass
            ? fmt::format("pass: narrowest {:.0f} mm across, area cv {:.2f}",
                          c.metrics.min_size_across, c.metrics.area_cv)
            : "rejected: " + (c.metrics.reasons.empty() ? std::string("?") : c.metrics.reasons[0]);
    if (c.metrics.reasons.size() > 1)
      line2 += fmt::format(" (+{} more)", c.metrics.reasons.size() - 1);
    bool chosen = shown[k] == r.chosen;
    tiles += fmt::format(
        "<g class=\"candidate\" data-seed=\"{}\" data-rotation=\"{}\" data-pass=\"{}\">\n", c.seed,
        c.rotation_index, c.metrics.pass ? "true" : "false");
    tiles += fmt::format(
        "<rect x=\"{:.1f}\" y=\"{:.1f}\" width=\"{:.1f}\" height=\"{:.1f}\" fill=\"{}\" "
        "stroke=\"{}\" "
        "stroke-width=\"{}\"/>\n",
        x - 4, y - 4, w + 8, map_h + caption, c.metrics.pass ? "#f4fbf4" : "#fbf1f1",
        chosen ? "#1a7f1a" : "#bbb", chosen ? 3 : 1);
    tiles += map;
    tiles += fmt::format(
        "<text x=\"{:.1f}\" y=\"{:.1f}\" font-family=\"sans-serif\" font-size=\"12\" "
        "font-weight=\"{}\">{}</text>\n",
        x, y + map_h + 14, chosen ? "bold" : "normal", escape(line1 + (chosen ? " - chosen" : "")));
    tiles += fmt::format(
        "<text x=\"{:.1f}\" y=\"{:.1f}\" font-family=\"sans-serif\" font-size=\"11\" fill=\"{}\">"
        "{}</text>\n</g>\n",
        x, y + map_h + 30, c.metrics.pass ? "#225522" : "#992222", escape(line2));
  }
  const int rows = (static_cast<int>(shown.size()) + cols - 1) / cols;
  const double width = cols * (w + 10) + 10, height = top + rows * (map_h + caption + 10) + 10;
  std::string out = fmt::format(
      "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<svg xmlns=\"http://www.w3.org/2000/svg\" "
      "width=\"{0:.0f}\" "
      "height=\"{1:.0f}\" viewBox=\"0 0 {0:.0f} {1:.0f}\">\n<rect width=\"100%\" height=\"100%\" "
      "fill=\"white\"/>\n",
      width, height);
  if (!o.title.empty())
    out += fmt::format(
        "<text x=\"{:.1f}\" y=\"26\" text-anchor=\"middle\" font-family=\"sans-serif\" "
        "font-size=\"18\">{}</text>\n",
        width / 2, escape(o.title));
  return out + tiles + "</svg>\n";
}

}  // namespace sherd
