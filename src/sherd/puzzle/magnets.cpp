#include "sherd/puzzle/magnets.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <limits>
#include <numbers>
#include <sstream>

#include "sherd/base/errors.h"
#include "sherd/fracture/sphere.h"
#include "sherd/fracture/spherical_polygon.h"

namespace sherd {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
//! mm: the most the inner face (or the core face) may vary over a hole's disc, along its axis.
constexpr double kMaxFaceUnevenness = 0.5;

void check_options(const MagnetOptions& o) {
  if (!(o.diameter > 0) || !(o.height > 0))
    throw ConfigError(fmt::format("magnets.diameter ({}) and magnets.height ({}) must be > 0 mm",
                                  o.diameter, o.height));
  if (!(o.diameter_clearance >= 0) || !(o.depth_clearance >= 0) || !(o.edge_margin >= 0) ||
      !(o.skin >= 0))
    throw ConfigError(
        "magnets.diameter_clearance, depth_clearance, edge_margin and skin must be >= 0 mm");
  if (o.k_min < 0 || o.k_max < o.k_min)
    throw ConfigError(fmt::format("magnets.k_min ({}) and k_max ({}) need 0 <= k_min <= k_max",
                                  o.k_min, o.k_max));
  if (!(o.area_per_magnet > 0)) throw ConfigError("magnets.area_per_magnet must be > 0 mm²");
  if (!(o.grid_step > 0) || o.sides < 6)
    throw ConfigError("magnets.grid_step must be > 0 and magnets.sides >= 6");
}

//! Unit vectors u, w perpendicular to axis, chosen as puzzle.scad's sherd_hole does.
void hole_frame(const Vec3& axis, Vec3& u, Vec3& w) {
  const DiscFrame f = disc_frame(axis);
  u = f.u;
  w = f.w;
}

//! The material interval [in, out] of a line that contains axial coordinate x,
//! or the first one starting after x; empty (in > out) when there is none.
std::pair<double, double> interval_at_or_after(const std::vector<double>& hits, double x) {
  for (std::size_t i = 0; i + 1 < hits.size(); i += 2)
    if (hits[i + 1] >= x) return {hits[i], hits[i + 1]};
  return {kInf, -kInf};
}

struct Candidate {
  Magnet magnet;
  double face_min = 0, face_max = 0;  // inner-face axial range over the hole disc
  std::string failure;                // empty when the hole fits
  bool near_edge = false;             // failed for being too near a fracture wall
};

//! The material intervals of the line through p along a, as offsets from p.
std::vector<double> hits_along(const Bvh& bvh, const Vec3& p, const Vec3& a) {
  return line_hits(bvh, p, a);
}

//! Offsets along a from P of the inner face on the lines through the disc
//! points P + x u + y w (first the centre); NaN where a line finds no face near P.
struct DiscSample {
  std::vector<std::array<double, 2>> xy;
  std::vector<std::pair<double, double>> walls;  // shell interval (entry, exit) per line
  bool ok = true;
};

DiscSample sample_disc(const Bvh& shell, const Vec3& p, const Vec3& a, double rh) {
  Vec3 u, w;
  hole_frame(a, u, w);
  DiscSample s;
  s.xy.push_back({0, 0});
  for (double r : {rh / 2, rh})
    for (int k = 0; k < 8; ++k) {
      const double t = 2 * std::numbers::pi * (k + (r < rh ? 0.5 : 0)) / 8;
      s.xy.push_back({r * std::cos(t), r * std::sin(t)});
    }
  for (const auto& q : s.xy) {
    const Vec3 o = p + q[0] * u + q[1] * w;
    auto iv = interval_at_or_after(hits_along(shell, o, a), -2 * rh - 1);
    if (!(iv.first <= iv.second) || std::abs(iv.first) > 2 * rh) {
      s.ok = false;
      return s;
    }
    s.walls.push_back(iv);
  }
  return s;
}

//! The axis of the plane that fits the face offsets of s best (least squares
//! over the symmetric disc samples), from the sampling axis a.
Vec3 fitted_normal(const DiscSample& s, const Vec3& a) {
  Vec3 u, w;
  hole_frame(a, u, w);
  double sxx = 0, syy = 0, sxe = 0, sye = 0;
  for (std::size_t k = 0; k < s.xy.size(); ++k) {
    const double x = s.xy[k][0], y = s.xy[k][1], e = s.walls[k].first;
    sxx += x * x, syy += y * y, sxe += x * e, sye += y * e;
  }
  return normalized(a - (sxe / sxx) * u - (sye / syy) * w);
}

//! Evaluates a hole at the face point on direction d: its axis, the faces over
//! the disc, skin, edges, core room.
Candidate evaluate(const Vec3& d, const std::vector<Vec3>& outline, const Bvh& shell,
                   const Bvh* core, const MagnetOptions& opt, double kerf) {
  Candidate c;
  Magnet& m = c.magnet;
  m.direction = d;
  m.hole_diameter = opt.diameter + opt.diameter_clearance;
  const double rh = prism_radius(m.hole_diameter / 2, opt.sides);
  // Inner face: the first shell interval of the axis ray from O.
  std::vector<double> axis_hits = ray_hits(shell, {0, 0, 0}, d);
  if (axis_hits.size() < 2) {
    c.failure = "the ray from O misses the shell";
    return c;
  }
  m.piece_face_r = axis_hits[0];
  // The fracture walls are planes through O, so the distance to them grows in
  // proportion along d. A hole whose rim is too near them at the face point
  // fails anyway, so it fails now, before its lines are cast.
  const double wall_per_mm = distance_to_walls(outline, d);
  if (m.piece_face_r * wall_per_mm - rh < opt.edge_margin + kerf / 2) {
    m.edge_distance = m.piece_face_r * wall_per_mm - rh;
    c.failure = fmt::format("{:.2f} mm from a fracture edge, need {}", m.edge_distance,
                            opt.edge_margin + kerf / 2);
    c.near_edge = true;
    return c;
  }
  // The hole axis: the normal of the plane that fits the inner face over the
  // disc, found from the radial lines and refined twice, so that the magnet
  // sits at one depth below the face all round (the paper's "consistent depth").
  const Vec3 p = m.piece_face_r * d;
  Vec3 a = d;
  DiscSample disc;
  for (int pass = 0; pass < 3; ++pass) {
    disc = sample_disc(shell, p, a, rh);
    if (!disc.ok) {
      c.failure = "the inner face is broken or too steep over the hole";
      return c;
    }
    if (pass < 2) {
      a = fitted_normal(disc, a);
      if (dot(a, d) < 0.25) {  // more than ~75 degrees off the radial line
        c.failure = "the inner face is too steep over the hole";
        return c;
      }
    }
  }
  m.axis = a;
  c.face_min = kInf, c.face_max = -kInf;
  for (const auto& iv : disc.walls)
    c.face_min = std::min(c.face_min, iv.first), c.face_max = std::max(c.face_max, iv.first);
  m.face_unevenness = c.face_max - c.face_min;
  if (m.face_unevenness > kMaxFaceUnevenness) {
    c.failure = fmt::format("the inner face is too uneven over the hole ({:.2f} mm, need <= {})",
                            m.face_unevenness, kMaxFaceUnevenness);
    return c;
  }
  // The bottom: the magnet's height plus clearance below the deepest face
  // point over the disc, which lies within kMaxFaceUnevenness of the face at P.
  const double bottom = std::max(0.0, c.face_max) + opt.height + opt.depth_clearance;
  m.hole_depth = bottom;
  m.skin = kInf;
  for (const auto& iv : disc.walls) m.skin = std::min(m.skin, iv.second - bottom);
  if (m.skin < opt.skin) {
    c.failure =
        fmt::format("wall too thin: {:.2f} mm left beyond the hole, need {}", m.skin, opt.skin);
    return c;
  }
  m.edge_distance = std::min(distance_to_walls(outline, p + c.face_min * a),
                             distance_to_walls(outline, p + bottom * a)) -
                    rh;
  if (m.edge_distance < opt.edge_margin + kerf / 2) {
    c.failure = fmt::format("{:.2f} mm from a fracture edge, need {}", m.edge_distance,
                            opt.edge_margin + kerf / 2);
    c.near_edge = true;
    return c;
  }
  // Core face: the last core surface crossing before the piece face, per line.
  Vec3 u, w;
  hole_frame(a, u, w);
  double core_min = kInf, core_max = -kInf, core_floor = -kInf, core_axis = 0;
  for (std::size_t i = 0; i < disc.xy.size(); ++i) {
    const double face = disc.walls[i].first;
    double top = -kInf, below = -kInf;
    if (core) {
      const Vec3 o = p + disc.xy[i][0] * u + disc.xy[i][1] * w;
      std::vector<double> h = hits_along(*core, o, a);
      for (std::size_t j = 1; j < h.size(); j += 2)
        if (h[j] < face) top = h[j], below = h[j - 1];
      if (!(top > -kInf)) {
        c.failure = "no core surface under the piece face";
        return c;
      }
    } else {
      top = face - opt.clearance;
    }
    if (i == 0) core_axis = top;
    core_min = std::min(core_min, top), core_max = std::max(core_max, top);
    core_floor = std::max(core_floor, below);
  }
  if (core_max - core_min > kMaxFaceUnevenness) {
    c.failure = fmt::format("the core face is too uneven under the hole ({:.2f} mm, need <= {})",
                            core_max - core_min, kMaxFaceUnevenness);
    return c;
  }
  m.core_face_r = m.piece_face_r + core_axis;
  const double core_bottom = core_min - opt.height - opt.depth_clearance;
  m.core_hole_depth = core_axis - core_bottom;
  if (core_bottom - core_floor < opt.skin) {
    c.failure = "core too thin under the hole";
    return c;
  }
  // Spindle and section cuts: the core hole (from its bottom out to the face) keeps skin from them.
  const HoleCylinder ch = core_hole(m, opt);
  if (opt.spindle_diameter > 0 &&
      distance_to_z_axis(ch) - rh < opt.spindle_diameter / 2 + opt.skin) {
    c.failure = "the core hole would open into the spindle hole";
    return c;
  }
  if (opt.sections > 0) {
    const std::vector<Vec3> pts = hole_prism_points(ch, opt.sides);
    for (int k = 0; k < opt.sections; ++k) {
      const double an = 2 * std::numbers::pi * k / opt.sections;
      const Vec3 along{std::cos(an), std::sin(an), 0}, n{-std::sin(an), std::cos(an), 0};
      double lo = kInf, hi = -kInf, reach = -kInf;
      for (const Vec3& q : pts)
        lo = std::min(lo, dot(q, n)), hi = std::max(hi, dot(q, n)),
        reach = std::max(reach, dot(q, along));
      if (reach > 0 && lo < opt.skin && hi > -opt.skin) {
        c.failure = fmt::format("the core hole would cross the section cut at {:.0f} deg",
                                360.0 * k / opt.sections);
        return c;
      }
    }
  }
  // An open vessel's core is cut at its mouth: the hole, from its bottom to the core's face,
  // keeps skin below that plane (beyond it the core surface is cut away with the hole).
  if (opt.core_cut) {
    HoleCylinder in_core = ch;
    in_core.r1 = m.core_face_r;
    for (const Vec3& q : hole_prism_points(in_core, opt.sides))
      if (dot(q - opt.core_cut->point, opt.core_cut->normal) > -opt.skin) {
        c.failure = "the core hole would cross the plane the core is cut at (the mouth)";
        return c;
      }
  }
  return c;
}

//! Directions on a Fibonacci sphere with about `step` radians between neighbours.
std::vector<Vec3> fibonacci_directions(double step) {
  const int n = static_cast<int>(std::min(4e6, std::ceil(4 * std::numbers::pi / (step * step))));
  std::vector<Vec3> out;
  out.reserve(static_cast<std::size_t>(n));
  const double golden = std::numbers::pi * (3 - std::sqrt(5.0));
  for (int i = 0; i < n; ++i) {
    const double z = 1 - (2 * i + 1.0) / n, r = std::sqrt(std::max(0.0, 1 - z * z));
    out.push_back({r * std::cos(golden * i), r * std::sin(golden * i), z});
  }
  return out;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

}  // namespace

int magnets_for_area(double area, const MagnetOptions& opt) {
  const double extra = std::floor(std::max(0.0, area) / opt.area_per_magnet);
  return static_cast<int>(std::clamp(opt.k_min + extra, double(opt.k_min), double(opt.k_max)));
}

double prism_radius(double radius, int sides) {
  return radius / std::cos(std::numbers::pi / sides);
}

double distance_to_walls(const std::vector<Vec3>& outline, const Vec3& p) {
  double best = kInf;
  auto to_ray = [&](const Vec3& c) {
    const double t = dot(p, c);
    return t > 0 ? norm(p - t * c) : norm(p);
  };
  for (std::size_t i = 0; i < outline.size(); ++i) {
    const Vec3& a = outline[i];
    const Vec3& b = outline[(i + 1) % outline.size()];
    const Vec3 n = normalized(cross(a, b));
    const Vec3 q = p - dot(p, n) * n;
    double dist;
    if (dot(cross(a, q), n) >= 0 && dot(cross(q, b), n) >= 0 && dot(q, a + b) > 0)
      dist = std::abs(dot(p, n));
    else
      dist = std::min(to_ray(a), to_ray(b));
    best = std::min(best, dist);
  }
  return best;
}

Vec3 hole_axis(const Magnet& m) { return norm(m.axis) > 0.5 ? m.axis : m.direction; }

double distance_to_z_axis(const HoleCylinder& h) {
  // |origin_xy + t axis_xy|² is a parabola in t: its least value on [r0, r1].
  const double ox = h.origin.x, oy = h.origin.y, ax = h.axis.x, ay = h.axis.y;
  const double aa = ax * ax + ay * ay;
  double t = aa > 0 ? -(ox * ax + oy * ay) / aa : h.r0;
  t = std::clamp(t, std::min(h.r0, h.r1), std::max(h.r0, h.r1));
  return std::hypot(ox + t * ax, oy + t * ay);
}

namespace {

//! The line of m's holes: origin and axis such that t = piece_face_r is the face point.
HoleCylinder hole_line(const Magnet& m) {
  HoleCylinder h;
  h.axis = hole_axis(m);
  h.origin = m.piece_face_r * m.direction - m.piece_face_r * h.axis;
  h.radius = m.hole_diameter / 2;
  return h;
}

//! How far the face over the disc may come nearer O than the face point, mm.
double face_slack(const Magnet& m, const MagnetOptions& opt) {
  // A radial hole (an old plan) meets a steep face up to a radius nearer.
  return norm(m.axis) > 0.5 ? kMaxFaceUnevenness : prism_radius(m.hole_diameter / 2, opt.sides);
}

}  // namespace

HoleCylinder piece_hole(const Magnet& m, const MagnetOptions& opt) {
  HoleCylinder h = hole_line(m);
  h.r0 = m.piece_face_r - face_slack(m, opt) - opt.overshoot;
  h.r1 = m.piece_face_r + m.hole_depth;
  return h;
}

HoleCylinder core_hole(const Magnet& m, const MagnetOptions& opt) {
  HoleCylinder h = hole_line(m);
  // Stop short of the piece face so the core hole never reaches the piece.
  const double top =
      std::min(m.core_face_r + face_slack(m, opt) + opt.overshoot, m.piece_face_r - 0.01);
  h.r0 = m.core_face_r - m.core_hole_depth;
  h.r1 = std::max(top, m.core_face_r);
  return h;
}

std::vector<Vec3> hole_prism_points(const HoleCylinder& h, int sides) {
  Vec3 u, w;
  hole_frame(h.axis, u, w);
  const double rho = prism_radius(h.radius, sides);
  std::vector<Vec3> pts;
  for (int ring = 0; ring < 2; ++ring)
    for (int j = 0; j < sides; ++j) {
      const double a = 2 * std::numbers::pi * j / sides;
      pts.push_back(h.origin + (ring == 0 ? h.r0 : h.r1) * h.axis +
                    rho * (std::cos(a) * u + std::sin(a) * w));
    }
  return pts;
}

MagnetPlacement place_magnets(const std::vector<Vec3>& outline, const Bvh& shell, const Bvh* core,
                              const MagnetOptions& opt, double kerf) {
  check_options(opt);
  MagnetPlacement out;
  const Vec3 centre = normalized(interior_point(outline));
  std::vector<double> centre_hits = ray_hits(shell, {0, 0, 0}, centre);
  const double r_est = centre_hits.empty() ? 100.0 : centre_hits.front();
  PolygonLocator locator(outline);
  std::vector<Candidate> good;
  std::vector<double> faces;
  std::size_t tried = 0;
  // Why the last candidate failed; a reason other than a near wall says more
  // (every piece has candidates near its walls), so it wins.
  std::string last_failure, last_edge_failure;
  double cap =
      1;  // cosine of the smallest cap about centre holding the outline: skip the rest cheaply
  for (const Vec3& v : outline) cap = std::min(cap, dot(v, centre));
  if (cap < 0.05) cap = -2;  // a cap of 90 degrees or more is not convex: no shortcut
  // A coarse grid first; the fine one only where the coarse one finds too little
  // room to choose well-spread holes from (small or thin pieces).
  for (double step : {4 * opt.grid_step, opt.grid_step}) {
    good.clear(), faces.clear(), tried = 0;
    for (const Vec3& d : fibonacci_directions(step / r_est)) {
      if (dot(d, centre) < cap - 1e-9 || !locator.contains(d)) continue;
      ++tried;
      Candidate c = evaluate(d, outline, shell, core, opt, kerf);
      if (c.magnet.piece_face_r > 0) faces.push_back(c.magnet.piece_face_r);
      if (c.failure.empty())
        good.push_back(std::move(c));
      else
        (c.near_edge ? last_edge_failure : last_failure) = c.failure;
    }
    if (good.size() >= static_cast<std::size_t>(3 * std::max(1, opt.k_max))) break;
  }
  const double r_face = faces.empty() ? r_est : median(faces);
  out.inner_area = spherical_polygon_area(outline) * r_face * r_face;
  out.planned = magnets_for_area(out.inner_area, opt);
  if (good.empty()) {
    if (out.planned > 0)
      out.problems.push_back(fmt::format("no room for a magnet among {} candidates (last: {})",
                                         tried,
                                         !last_failure.empty()        ? last_failure
                                         : !last_edge_failure.empty() ? last_edge_failure
                                                                      : "none inside the outline"));
    return out;
  }
  auto first =
      std::max_element(good.begin(), good.end(), [](const Candidate& a, const Candidate& b) {
        return a.magnet.edge_distance < b.magnet.edge_distance;
      });
  std::vector<Vec3> chosen;
  auto face_point = [](const Magnet& m) { return m.piece_face_r * m.direction; };
  if (out.planned > 0)
    out.magnets.push_back(first->magnet), chosen.push_back(face_point(first->magnet));
  const double spacing = opt.diameter + opt.diameter_clearance + 2 * opt.skin;
  while (static_cast<int>(out.magnets.size()) < out.planned) {
    double best = 0;
    const Candidate* pick = nullptr;
    for (const Candidate& c : good) {
      double nearest = kInf;
      for (const Vec3& p : chosen) nearest = std::min(nearest, distance(p, face_point(c.magnet)));
      if (nearest > best) best = nearest, pick = &c;
    }
    if (!pick || best < spacing) {
      out.problems.push_back(
          fmt::format("room for only {} of {} magnets", out.magnets.size(), out.planned));
      break;
    }
    out.magnets.push_back(pick->magnet);
    chosen.push_back(face_point(pick->magnet));
  }
  return out;
}

MagnetPlacement magnets_at(const std::vector<Vec3>& points, const std::vector<Vec3>& outline,
                           const Bvh& shell, const Bvh* core, const MagnetOptions& opt,
                           double kerf) {
  check_options(opt);
  MagnetPlacement out;
  PolygonLocator locator(outline);
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Vec3 d = normalized(points[i]);
    if (!locator.contains(d)) continue;
    Candidate c = evaluate(d, outline, shell, core, opt, kerf);
    if (c.failure.empty()) {
      bool overlaps = false;
      for (const Magnet& m : out.magnets)
        overlaps |= distance(m.piece_face_r * m.direction, c.magnet.piece_face_r * d) <
                    opt.diameter + opt.diameter_clearance + opt.skin;
      if (overlaps)
        out.problems.push_back(
            fmt::format("magnet point {}: overlaps an earlier point's hole", i + 1));
      else
        out.magnets.push_back(c.magnet);
    } else {
      out.problems.push_back(fmt::format("magnet point {}: {}", i + 1, c.failure));
    }
  }
  out.planned = static_cast<int>(out.magnets.size());
  return out;
}

std::vector<MagnetPlacement> magnets_from_points(const std::vector<Vec3>& points,
                                                 const std::vector<std::vector<Vec3>>& outlines,
                                                 const std::vector<int>& base_pieces,
                                                 const Bvh& shell, const Bvh* core,
                                                 const MagnetOptions& opt, double kerf) {
  std::vector<MagnetPlacement> out(outlines.size());
  std::vector<PolygonLocator> locators;
  for (const auto& o : outlines) locators.emplace_back(o);
  std::vector<int> owner(points.size(), -1);
  for (std::size_t i = 0; i < points.size(); ++i)
    for (std::size_t f = 0; f < outlines.size() && owner[i] < 0; ++f)
      if (locators[f].contains(normalized(points[i]))) owner[i] = static_cast<int>(f);
  for (std::size_t f = 0; f < outlines.size(); ++f) {
    const bool base =
        std::find(base_pieces.begin(), base_pieces.end(), static_cast<int>(f)) != base_pieces.end();
    std::vector<Vec3> mine;
    for (std::size_t i = 0; i < points.size(); ++i)
      if (owner[i] == static_cast<int>(f)) {
        if (base)
          out[f].problems.push_back(fmt::format(
              "magnet point {} lies in base piece {}; base pieces get no magnets", i + 1, f + 1));
        else
          mine.push_back(points[i]);
      }
    if (!base) {
      // Keep the file's numbering in the messages.
      MagnetPlacement p = magnets_at(mine, outlines[f], shell, core, opt, kerf);
      std::size_t j = 0;
      for (std::size_t i = 0; i < points.size(); ++i)
        if (owner[i] == static_cast<int>(f)) {
          const std::string local = fmt::format("magnet point {}:", ++j);
          for (auto& msg : p.problems)
            if (msg.rfind(local, 0) == 0)
              msg = fmt::format("magnet point {}:", i + 1) + msg.substr(local.size());
        }
      out[f].magnets = std::move(p.magnets);
      out[f].problems.insert(out[f].problems.end(), p.problems.begin(), p.problems.end());
      out[f].planned = static_cast<int>(out[f].magnets.size());
    }
  }
  for (std::size_t i = 0; i < points.size(); ++i)
    if (owner[i] < 0 && !outlines.empty())
      out[0].problems.push_back(fmt::format("magnet point {} lies in no fragment", i + 1));
  return out;
}

std::vector<Vec3> read_magnet_points(const std::string& path) {
  std::ifstream in(path);
  if (!in)
    throw InputError(
        fmt::format("{}: cannot open the magnet points file; check magnets.points", path));
  std::vector<Vec3> out;
  int line_no = 0;
  for (std::string line; std::getline(in, line);) {
    ++line_no;
    line = line.substr(0, line.find('#'));
    std::replace(line.begin(), line.end(), ',', ' ');
    std::istringstream s(line);
    Vec3 p;
    if (!(s >> p.x)) continue;
    if (!(s >> p.y >> p.z) || norm(p) == 0)
      throw InputError(
          fmt::format("{}:{}: need three numbers x y z (not all 0) a line", path, line_no));
    out.push_back(p);
  }
  return out;
}

std::vector<PaperHole> paper_holes(const std::vector<Magnet>& magnets, const MagnetOptions& opt,
                                   const Bvh& shell) {
  std::vector<PaperHole> out;
  for (const Magnet& m : magnets) {
    std::vector<double> h = ray_hits(shell, {0, 0, 0}, m.direction);
    const double outer = h.size() >= 2 ? h[1] : m.piece_face_r + m.hole_depth + opt.skin;
    const double offset = (outer - m.piece_face_r) - m.hole_depth;
    out.push_back({m.direction, m.hole_diameter / 2, offset, 2 * outer + 10});
  }
  return out;
}

}  // namespace sherd
