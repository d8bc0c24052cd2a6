#include "sherd/report/pattern_svg.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "sherd/fracture/sphere.h"

namespace sherd {
namespace {

constexpr double kPi = std::numbers::pi;
const double kSqrt2 = std::sqrt(2.0);
constexpr double kStep = kPi / 180;  // sampling step along edges and the map outline

using Point = std::pair<double, double>;  // map coordinates, y up

// A point of the map outline by its parameter s in [0, 2): s in [0, 1] climbs
// the right edge (longitude +pi) from the south pole to the north pole,
// s in [1, 2] descends the left edge (longitude -pi). Increasing s runs
// counter-clockwise round the map.
Point rim_point(double s) {
  s = std::fmod(s + 4, 2);
  const double lat = s <= 1 ? (2 * s - 1) * kPi / 2 : (3 - 2 * s) * kPi / 2;
  const double x = 2 * kSqrt2 * std::cos(lat);
  return {s <= 1 ? x : -x, kSqrt2 * std::sin(lat)};
}

// Parameter of a seam point of latitude lat, on the +pi (right) or -pi side.
double rim_parameter(double lat, bool right) {
  const double u = lat / (kPi / 2);
  return right ? (u + 1) / 2 : 1 + (1 - u) / 2;
}

// The outline sampled along great circles, as unit vectors.
std::vector<Vec3> sampled_ring(const std::vector<Vec3>& outline) {
  std::vector<Vec3> ring;
  for (std::size_t i = 0; i < outline.size(); ++i) {
    const Vec3& a = outline[i];
    const Vec3& b = outline[(i + 1) % outline.size()];
    const int steps = std::max(1, static_cast<int>(std::ceil(arc_length(a, b) / kStep)));
    for (int k = 0; k < steps; ++k)
      ring.push_back(normalized(a * (1.0 - k / double(steps)) + b * (k / double(steps))));
  }
  return ring;
}

struct Chain {
  std::vector<Point> points;
  double s_in = 0, s_out = 0;  // rim parameters where the chain enters / leaves
};

// The fragment on the map as closed rings (y up, interior to the left of
// CCW rings; a CW ring means "everything but this").
std::vector<std::vector<Point>> map_rings(const std::vector<Vec3>& outline) {
  const std::vector<Vec3> ring = sampled_ring(outline);
  // Cut the ring where it crosses the seam (the half plane y = 0, x < 0).
  std::vector<Chain> chains(1);
  bool crossed = false;
  for (std::size_t i = 0; i < ring.size(); ++i) {
    const Vec3& p = ring[i];
    const Vec3& q = ring[(i + 1) % ring.size()];
    chains.back().points.push_back(hammer_projection(p));
    const bool p_west = p.y < 0, q_west = q.y < 0;  // y = 0 counts as the +pi side
    if (p_west == q_west) continue;
    const double t = p.y / (p.y - q.y);
    Vec3 c = normalized(p + (q - p) * t);
    if (c.x >= 0) continue;  // crosses longitude 0, not the seam
    c.y = 0;
    const double lat = std::asin(std::clamp(c.z, -1.0, 1.0));
    // Leaving from the west (y < 0) side exits at longitude -pi, left edge.
    chains.back().points.push_back(rim_point(rim_parameter(lat, !p_west)));
    chains.back().s_out = rim_parameter(lat, !p_west);
    crossed = true;
    chains.push_back({});
    chains.back().s_in = rim_parameter(lat, p_west);
    chains.back().points.push_back(rim_point(chains.back().s_in));
  }
  if (!crossed) return {chains.front().points};
  // The last chain runs on into the first one.
  Chain& last = chains.back();
  last.points.insert(last.points.end(), chains.front().points.begin(), chains.front().points.end());
  last.s_out = chains.front().s_out;
  chains.erase(chains.begin());

  // Join chains along the rim, counter-clockwise from each exit to the next entry.
  std::vector<std::vector<Point>> rings;
  std::vector<bool> used(chains.size(), false);
  for (std::size_t start = 0; start < chains.size(); ++start) {
    if (used[start]) continue;
    std::vector<Point> out;
    std::size_t cur = start;
    while (!used[cur]) {
      used[cur] = true;
      const Chain& c = chains[cur];
      out.insert(out.end(), c.points.begin(), c.points.end());
      std::size_t next = cur;
      double best = 3;
      for (std::size_t k = 0; k < chains.size(); ++k) {
        const double gap = std::fmod(chains[k].s_in - c.s_out + 4, 2);
        if (gap < best) best = gap, next = k;
      }
      for (double s = kStep / kPi * 2; s < best; s += kStep / kPi * 2)
        out.push_back(rim_point(c.s_out + s));
      cur = next;
    }
    rings.push_back(std::move(out));
  }
  return rings;
}

double shoelace(const std::vector<Point>& ring) {
  double a = 0;
  for (std::size_t i = 0; i < ring.size(); ++i) {
    const Point& p = ring[i];
    const Point& q = ring[(i + 1) % ring.size()];
    a += p.first * q.second - q.first * p.second;
  }
  return a / 2;
}

}  // namespace

std::string soft_colour(int i) {
  const double h = std::fmod(i * 137.50776405, 360.0);
  const double s = 0.55, l = i % 2 ? 0.80 : 0.72;
  const double c = (1 - std::abs(2 * l - 1)) * s;
  const double x = c * (1 - std::abs(std::fmod(h / 60, 2) - 1));
  double r = 0, g = 0, b = 0;
  if (h < 60)
    r = c, g = x;
  else if (h < 120)
    r = x, g = c;
  else if (h < 180)
    g = c, b = x;
  else if (h < 240)
    g = x, b = c;
  else if (h < 300)
    r = x, b = c;
  else
    r = c, b = x;
  const double m = l - c / 2;
  auto byte = [&](double v) { return static_cast<int>(std::lround((v + m) * 255)); };
  return fmt::format("#{:02x}{:02x}{:02x}", byte(r), byte(g), byte(b));
}

std::pair<double, double> hammer_projection(const Vec3& v) {
  const Vec3 u = normalized(v);
  const double lat = std::asin(std::clamp(u.z, -1.0, 1.0));
  const double lon = std::atan2(u.y, u.x);
  const double d = std::sqrt(1 + std::cos(lat) * std::cos(lon / 2));
  return {2 * kSqrt2 * std::cos(lat) * std::sin(lon / 2) / d, kSqrt2 * std::sin(lat) / d};
}

std::string pattern_svg(const Pattern& pattern, const SvgOptions& options) {
  const double margin = 12;
  const double scale = (options.width - 2 * margin) / (4 * kSqrt2);
  const double title_h = options.title.empty() ? 0 : 28;
  const double cx = options.width / 2, cy = title_h + margin + kSqrt2 * scale;
  const double height = title_h + 2 * margin + 2 * kSqrt2 * scale;
  auto px = [&](const Point& p) {
    return fmt::format("{:.2f},{:.2f}", cx + scale * p.first, cy - scale * p.second);
  };

  const int count = static_cast<int>(pattern.fragments.size());
  std::string svg = fmt::format(
      "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{0:.0f}\" height=\"{1:.0f}\" viewBox=\"0 "
      "0 {0:.0f} {1:.0f}\">\n"
      "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n",
      options.width, height);
  if (!options.title.empty())
    svg += fmt::format(
        "<text x=\"{:.1f}\" y=\"22\" text-anchor=\"middle\" font-family=\"sans-serif\" "
        "font-size=\"18\">{}</text>\n",
        cx, xml_escape(options.title));
  svg += "<g stroke=\"#333\" stroke-width=\"0.8\" stroke-linejoin=\"round\">\n";
  for (int i = 0; i < count; ++i) {
    const std::vector<std::vector<Point>> rings = map_rings(pattern.fragments[i].outline);
    double signed_area = 0;
    for (const auto& r : rings) signed_area += shoelace(r);
    std::string d;
    if (signed_area < 0) {  // a single clockwise ring: the fragment is the rest of the map
      d += "M";
      for (double s = 0; s < 2; s += kStep / kPi * 2) {
        d += ' ';
        d += px(rim_point(s));
      }
      d += " Z ";
    }
    for (const auto& r : rings) {
      d += "M";
      for (const Point& p : r) {
        d += ' ';
        d += px(p);
      }
      d += " Z ";
    }
    const bool bold = i < static_cast<int>(options.highlight.size()) && options.highlight[i];
    svg += fmt::format(
        "<path class=\"fragment\" data-piece=\"{}\" fill=\"{}\" fill-rule=\"evenodd\"{} "
        "d=\"{}\"/>\n",
        piece_name(i, count).substr(6), soft_colour(i),
        bold ? " stroke=\"#b00\" stroke-width=\"2.2\"" : "", d);
  }
  svg += "</g>\n";
  svg += fmt::format(
      "<ellipse cx=\"{:.2f}\" cy=\"{:.2f}\" rx=\"{:.2f}\" ry=\"{:.2f}\" fill=\"none\" "
      "stroke=\"black\" "
      "stroke-width=\"1.5\"/>\n",
      cx, cy, 2 * kSqrt2 * scale, kSqrt2 * scale);
  // About a third of a typical fragment's width on the map.
  const double font = std::clamp(0.3 * scale * std::sqrt(4 * kPi / std::max(count, 1)), 6.0, 16.0);
  svg += fmt::format("<g font-family=\"sans-serif\" text-anchor=\"middle\" font-size=\"{:.1f}\">\n",
                     font);
  // Each label (number, and its note below) is a box around its site, moved apart from the
  // others where two would overlap and kept inside the picture where a site lies at its edge.
  struct Label {
    double x, y, w, h;
  };
  std::vector<Label> labels;
  for (int i = 0; i < count; ++i) {
    const Point p = hammer_projection(pattern.fragments[i].site);
    const bool noted = i < static_cast<int>(options.notes.size()) && !options.notes[i].empty();
    const double chars =
        std::max(2.0, noted ? 0.7 * static_cast<double>(options.notes[i].size()) : 0);
    labels.push_back({cx + scale * p.first, cy - scale * p.second + (noted ? font / 2 : 0),
                      0.62 * font * chars + 2, noted ? 2.1 * font : 1.2 * font});
  }
  const double top = title_h + 2, right = options.width - 2, bottom = height - 2;
  for (int round = 0; round < 60; ++round) {
    bool moved = false;
    for (std::size_t a = 0; a < labels.size(); ++a)
      for (std::size_t b = a + 1; b < labels.size(); ++b) {
        Label &la = labels[a], &lb = labels[b];
        const double ox = (la.w + lb.w) / 2 - std::abs(la.x - lb.x);
        const double oy = (la.h + lb.h) / 2 - std::abs(la.y - lb.y);
        if (ox <= 0 || oy <= 0) continue;
        moved = true;
        // Apart along the axis that needs the smaller move, half each.
        if (oy < ox) {
          const double m = (oy / 2 + 0.5) * (la.y < lb.y ? -1 : 1);
          la.y += m;
          lb.y -= m;
        } else {
          const double m = (ox / 2 + 0.5) * (la.x < lb.x ? -1 : 1);
          la.x += m;
          lb.x -= m;
        }
      }
    for (Label& l : labels) {
      l.x = std::clamp(l.x, 2 + l.w / 2, right - l.w / 2);
      l.y = std::clamp(l.y, top + l.h / 2, bottom - l.h / 2);
    }
    if (!moved) break;
  }
  for (int i = 0; i < count; ++i) {
    const Label& l = labels[static_cast<std::size_t>(i)];
    const bool noted = i < static_cast<int>(options.notes.size()) && !options.notes[i].empty();
    const double y = l.y - (noted ? font / 2 : 0);
    svg += fmt::format("<text x=\"{:.2f}\" y=\"{:.2f}\" dy=\"0.35em\">{}</text>\n", l.x, y,
                       piece_name(i, count).substr(6));
    if (noted)
      svg += fmt::format(
          "<text x=\"{:.2f}\" y=\"{:.2f}\" dy=\"0.35em\" font-size=\"{:.1f}\" "
          "fill=\"#555\">{}</text>\n",
          l.x, y + font, 0.7 * font, xml_escape(options.notes[i]));
  }
  svg += "</g>\n</svg>\n";
  return svg;
}

}  // namespace sherd
