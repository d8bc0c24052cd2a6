#include "sherd/puzzle/engrave.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <queue>

#include "sherd/base/errors.h"
#include "sherd/fracture/spherical_polygon.h"

namespace sherd {
namespace {

// Segments a..g of a seven-segment digit, as bits (a = 1, b = 2, ... g = 64).
constexpr int kDigits[10] = {0x3f, 0x06, 0x5b, 0x4f, 0x66, 0x6d, 0x7d, 0x07, 0x7f, 0x6f};

//! First material entry along the line o + t d after t = from; NaN if none.
double face_along(const Bvh& bvh, const Vec3& o, const Vec3& d, double from) {
  std::vector<double> h = ray_hits(bvh, o - 1e4 * d, d);
  for (std::size_t i = 0; i < h.size(); i += 2)
    if (h[i] - 1e4 > from) return h[i] - 1e4;
  return std::numeric_limits<double>::quiet_NaN();
}

// The digits' boxes bent onto the inner face around direction d (face at
// radius r); none when the face is not found under some corner.
std::optional<Engraving> engrave_at(Engraving e, const std::vector<std::array<double, 4>>& boxes,
                                    const Bvh& shell, const Vec3& d, double best_r,
                                    const EngraveOptions& opt) {
  const Vec3 up0 = std::abs(d.z) < 0.95 ? Vec3{0, 0, 1} : Vec3{0, 1, 0};
  const Vec3 up = normalized(up0 - dot(up0, d) * d);
  const Vec3 right = cross(d, up);  // seen from O looking along d, x right, y up
  e.centre = best_r * d;
  for (const auto& b : boxes) {
    TriMesh m;
    const double xs[2] = {b[0], b[2]}, ys[2] = {b[1], b[3]};
    // Corners like a unit cube (x + 2y + 4z), z along d: air side, then depth beyond the face.
    for (int k = 0; k < 8; ++k) {
      const Vec3 o = xs[k & 1] * right + ys[(k >> 1) & 1] * up;
      const double t = face_along(shell, o + e.centre - dot(e.centre, d) * d, d, 0.5 * best_r);
      if (std::isnan(t)) return std::nullopt;
      m.vertices.push_back(o + e.centre - dot(e.centre, d) * d +
                           (k >= 4 ? t + opt.depth : t - 1.0) * d);
    }
    const std::array<std::array<std::uint32_t, 3>, 12> tris = {{{0, 2, 1},
                                                                {1, 2, 3},
                                                                {4, 5, 6},
                                                                {5, 7, 6},
                                                                {0, 1, 4},
                                                                {1, 5, 4},
                                                                {2, 6, 3},
                                                                {3, 6, 7},
                                                                {0, 4, 2},
                                                                {2, 4, 6},
                                                                {1, 3, 5},
                                                                {3, 7, 5}}};
    m.triangles.assign(tris.begin(), tris.end());
    double vol = 0;  // the frame (right, up, d) is left-handed: orient by the sign of the volume
    for (const auto& t : m.triangles)
      vol += dot(m.vertices[t[0]], cross(m.vertices[t[1]], m.vertices[t[2]]));
    if (vol < 0)
      for (auto& t : m.triangles) std::swap(t[1], t[2]);
    for (const Vec3& v : m.vertices) e.radius = std::max(e.radius, distance(v, e.centre));
    e.solids.push_back(std::move(m));
  }
  return e;
}

}  // namespace

std::vector<std::array<double, 4>> seven_segment_boxes(const std::string& text, double height,
                                                       double stroke) {
  const double w = 0.55 * height, gap = 0.35 * height, s = stroke;
  const double total =
      static_cast<double>(text.size()) * w + static_cast<double>(text.size() - 1) * gap;
  std::vector<std::array<double, 4>> out;
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text[i] < '0' || text[i] > '9')
      throw ConfigError(fmt::format("engraving \"{}\": only digits can be engraved", text));
    const int bits = kDigits[text[i] - '0'];
    const double x0 = -total / 2 + static_cast<double>(i) * (w + gap), x1 = x0 + w,
                 y0 = -height / 2, y1 = height / 2, ym = 0;
    // Segments never touch (a gap g between them, like a display's): boxes that
    // touch or overlap leave non-manifold edges once bent onto a curved face.
    const double g = 0.3 * s, xa = x0 + s + g, xb = x1 - s - g;
    const std::array<std::array<double, 4>, 7> seg = {{
        {xa, y1 - s, xb, y1},             // a top
        {x1 - s, ym + g / 2, x1, y1},     // b upper right
        {x1 - s, y0, x1, ym - g / 2},     // c lower right
        {xa, y0, xb, y0 + s},             // d bottom
        {x0, y0, x0 + s, ym - g / 2},     // e lower left
        {x0, ym + g / 2, x0 + s, y1},     // f upper left
        {xa, ym - s / 2, xb, ym + s / 2}  // g middle
    }};
    for (int k = 0; k < 7; ++k)
      if (bits & (1 << k)) out.push_back(seg[static_cast<std::size_t>(k)]);
  }
  return out;
}

std::optional<Engraving> engrave_number(int number, const std::vector<Vec3>& outline,
                                        const Bvh& shell, const std::vector<HoleCylinder>& holes,
                                        double kerf, const EngraveOptions& opt) {
  Engraving e;
  e.text = std::to_string(number);
  const auto boxes = seven_segment_boxes(e.text, opt.height, opt.stroke);
  const double half_w = (static_cast<double>(e.text.size()) * 0.9 * opt.height) / 2,
               half_h = opt.height / 2;
  const double reach = std::hypot(half_w, half_h);
  const Vec3 c0 = normalized(interior_point(outline));
  // The grid's scale: where the shell lies along the centre, or (a piece at the
  // mouth of a pot, with no shell on that ray) along some outline vertex.
  std::vector<double> h0 = ray_hits(shell, {0, 0, 0}, c0);
  for (std::size_t i = 0; h0.empty() && i < outline.size(); ++i)
    h0 = ray_hits(shell, {0, 0, 0}, normalized(outline[i] * 3 + c0));
  if (h0.empty()) return std::nullopt;
  PolygonLocator locator(outline);
  double cap = 1;  // cosine of the smallest cap about c0 holding the outline
  for (const Vec3& v : outline) cap = std::min(cap, dot(v, c0));
  if (cap < 0.05) cap = -2;  // a cap of 90 degrees or more is not convex: no shortcut
  // Candidates: a Fibonacci grid of directions inside the outline; keep the one with the most room.
  const double step = opt.grid_step / h0.front();
  const int n = static_cast<int>(std::min(4e6, std::ceil(4 * std::numbers::pi / (step * step))));
  const double golden = std::numbers::pi * (3 - std::sqrt(5.0));
  // The grid's points run from z = 1 down to z = -1: visit only the band of z
  // that the cap about c0 spans (all of it when there is no cap).
  int first = 0, last = n - 1;
  if (cap > -1) {
    const double polar = std::acos(std::clamp(c0.z, -1.0, 1.0)),
                 half = std::acos(std::clamp(cap, -1.0, 1.0));
    const double z_hi = std::cos(std::max(0.0, polar - half)),
                 z_lo = std::cos(std::min(std::numbers::pi, polar + half));
    first = std::clamp(static_cast<int>(std::floor(((1 - z_hi) * n - 1) / 2)) - 1, 0, n - 1);
    last = std::clamp(static_cast<int>(std::ceil(((1 - z_lo) * n - 1) / 2)) + 1, 0, n - 1);
  }
  // The room from the walls at a spot grows with the distance t of the face
  // from O (they are planes through O), so the walls' room at t = reach_max,
  // the farthest any face point lies, bounds the room without casting a ray
  // (the holes, along the face normals, only take room away). The
  // candidates are visited by that bound, and a ray is cast only while the
  // bound could still beat the best room found: the spots then come out in
  // the order of a full sort by room (ties: grid order), as if every ray had
  // been cast.
  double reach_max = opt.shell_reach;
  if (reach_max <= 0)
    for (const Bvh::Tri& t : shell.tris)
      reach_max = std::max({reach_max, norm(t.a), norm(t.b), norm(t.c)});
  auto wall_room_at = [&](const Vec3& p) {
    return distance_to_walls(outline, p) - reach - opt.edge_margin - kerf / 2;
  };
  auto room_at = [&](const Vec3& p) {
    double room = wall_room_at(p);
    for (const HoleCylinder& hc : holes) {
      const Vec3 q = p - hc.origin;
      room = std::min(room, norm(q - dot(q, hc.axis) * hc.axis) - prism_radius(hc.radius, 32) -
                                reach - opt.hole_gap);
    }
    return room;
  };
  struct Candidate {
    double bound;
    int i;
    Vec3 d;
  };
  std::vector<Candidate> candidates;
  for (int i = first; i <= last; ++i) {
    const double z = 1 - (2 * i + 1.0) / n, r = std::sqrt(std::max(0.0, 1 - z * z));
    const Vec3 d{r * std::cos(golden * i), r * std::sin(golden * i), z};
    if (dot(d, c0) < cap - 1e-9 || !locator.contains(d)) continue;
    const double bound = wall_room_at(reach_max * d) + 1e-7;  // + rounding's worth
    if (bound > 0) candidates.push_back({bound, i, d});
  }
  std::sort(candidates.begin(), candidates.end(), [](const Candidate& a, const Candidate& b) {
    return a.bound > b.bound || (a.bound == b.bound && a.i < b.i);
  });
  struct Spot {
    double room;
    int i;
    Vec3 d;
    double r;
  };
  // Roomiest first, then grid order: the order a stable sort by room gives.
  auto after = [](const Spot& a, const Spot& b) {
    return a.room < b.room || (a.room == b.room && a.i > b.i);
  };
  std::priority_queue<Spot, std::vector<Spot>, decltype(after)> found(after);
  std::size_t next = 0;
  for (int tried = 0; tried < 24;) {
    while (next < candidates.size() &&
           (found.empty() || candidates[next].bound >= found.top().room)) {
      const Candidate& c = candidates[next++];
      const double t = first_hit(shell, {0, 0, 0}, c.d);
      if (!std::isfinite(t)) continue;
      const double room = room_at(t * c.d);
      if (room > 0) found.push({room, c.i, c.d, t});
    }
    if (found.empty()) break;
    const Spot best = found.top();
    found.pop();
    ++tried;
    if (auto e2 = engrave_at(e, boxes, shell, best.d, best.r, opt)) return e2;
  }
  return std::nullopt;
}

std::vector<TriMesh> guide_line_grooves(const std::vector<std::vector<Vec3>>& outlines,
                                        const Bvh& core, const GuideLineOptions& opt) {
  std::vector<TriMesh> out;
  std::vector<std::pair<Vec3, Vec3>> done;
  auto same = [](const Vec3& a, const Vec3& b) { return distance(a, b) < 1e-9; };
  auto core_r = [&](const Vec3& d) {
    std::vector<double> h = ray_hits(core, {0, 0, 0}, d);
    return h.empty() ? -1.0 : h.front();
  };
  for (const auto& outline : outlines)
    for (std::size_t i = 0; i < outline.size(); ++i) {
      const Vec3 a = outline[i], b = outline[(i + 1) % outline.size()];
      bool seen = false;
      for (const auto& [p, q] : done)
        seen |= (same(p, a) && same(q, b)) || (same(p, b) && same(q, a));
      if (seen) continue;
      done.push_back({a, b});
      const Vec3 n = normalized(cross(a, b));
      const double angle = std::atan2(norm(cross(a, b)), dot(a, b));
      const double r_mid = core_r(normalized(a + b));
      if (r_mid <= 0) continue;
      const int pieces = std::max(1, static_cast<int>(std::ceil(angle * r_mid / opt.segment)));
      // Each box reaches half a width past both ends of its stretch: boxes that only
      // touched face to face (neighbours on an edge, edges at a vertex) leave the
      // engine's difference with coincident vertices, a core that is not closed.
      const double reach = 0.5 * opt.width / (angle * r_mid);
      for (int k = 0; k < pieces; ++k) {
        // Points along the great circle from a to b.
        auto at = [&](double t) {
          return std::cos(t * angle) * a + std::sin(t * angle) * normalized(cross(n, a));
        };
        const double t0 = double(k) / pieces, t1 = double(k + 1) / pieces;
        const double rp = core_r(at(t0)), rq = core_r(at(t1));
        if (rp <= 0 || rq <= 0) continue;
        const Vec3 p = at(t0 - reach), q = at(t1 + reach);
        const double r0 = std::min(rp, rq) - opt.depth, r1 = std::max(rp, rq) + 0.3;
        TriMesh m;
        for (int c = 0; c < 8;
             ++c)  // x radial, y along the edge, z across the wall (like kerf slabs)
          m.vertices.push_back(((c & 1) ? r1 : r0) * ((c & 2) ? q : p) +
                               ((c & 4) ? 0.5 : -0.5) * opt.width * n);
        m.triangles = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                       {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
        double vol = 0;
        for (const auto& t : m.triangles)
          vol += dot(m.vertices[t[0]], cross(m.vertices[t[1]], m.vertices[t[2]]));
        if (vol < 0)
          for (auto& t : m.triangles) std::swap(t[1], t[2]);
        out.push_back(std::move(m));
      }
    }
  return out;
}

}  // namespace sherd
