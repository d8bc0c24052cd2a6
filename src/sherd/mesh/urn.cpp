#include "sherd/mesh/urn.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>

#include "sherd/base/errors.h"

namespace sherd {
namespace {

struct RZ {
  double r = 0, z = 0;
};
RZ lerp(RZ a, RZ b, double t) { return {a.r + (b.r - a.r) * t, a.z + (b.z - a.z) * t}; }
double dist(RZ a, RZ b) { return std::hypot(a.r - b.r, a.z - b.z); }

// Samples per profile segment of the dense curve everything else derives from.
constexpr int kDense = 400;

// Centripetal Catmull-Rom through the profile points (Barry-Goldman form):
// smooth like a thrown pot, without the loops of the uniform variant.
std::vector<RZ> spline(const std::vector<RZ>& p) {
  std::size_t n = p.size();
  auto at = [&](std::ptrdiff_t i) -> RZ {
    if (i < 0) return {2 * p[0].r - p[1].r, 2 * p[0].z - p[1].z};
    if (i >= static_cast<std::ptrdiff_t>(n))
      return {2 * p[n - 1].r - p[n - 2].r, 2 * p[n - 1].z - p[n - 2].z};
    return p[static_cast<std::size_t>(i)];
  };
  std::vector<RZ> out{p[0]};
  for (std::size_t s = 0; s + 1 < n; ++s) {
    auto i = static_cast<std::ptrdiff_t>(s);
    RZ p0 = at(i - 1), p1 = at(i), p2 = at(i + 1), p3 = at(i + 2);
    double t0 = 0, t1 = t0 + std::sqrt(dist(p0, p1)), t2 = t1 + std::sqrt(dist(p1, p2)),
           t3 = t2 + std::sqrt(dist(p2, p3));
    for (int k = 1; k <= kDense; ++k) {
      double t = t1 + (t2 - t1) * k / kDense;
      RZ a1 = lerp(p0, p1, (t - t0) / (t1 - t0)), a2 = lerp(p1, p2, (t - t1) / (t2 - t1)),
         a3 = lerp(p2, p3, (t - t2) / (t3 - t2));
      RZ b1 = lerp(a1, a2, (t - t0) / (t2 - t0)), b2 = lerp(a2, a3, (t - t1) / (t3 - t1));
      out.push_back(k == kDense ? p2 : lerp(b1, b2, (t - t1) / (t2 - t1)));
    }
  }
  return out;
}

// The closed meridian section, counter-clockwise in the (r, z) half-plane,
// as five pieces: base, outer wall (up), rim top, inner wall (down), floor.
struct Meridian {
  std::vector<RZ> pieces[5];
  static constexpr int kOuter = 1;
};

Meridian build_meridian(const UrnProfile& p) {
  std::vector<RZ> ctrl;
  for (auto [r, z] : p.outer) ctrl.push_back({r, z});
  std::vector<RZ> outer = spline(ctrl);
  const double t = p.wall_thickness, h = p.height();
  // Offset along the left normal (towards the axis when walking up).
  std::vector<RZ> offset(outer.size());
  for (std::size_t k = 0; k < outer.size(); ++k) {
    RZ a = outer[k == 0 ? 0 : k - 1], b = outer[std::min(k + 1, outer.size() - 1)];
    double tr = b.r - a.r, tz = b.z - a.z, len = std::hypot(tr, tz);
    offset[k] = {outer[k].r - t * tz / len, outer[k].z + t * tr / len};
    if (k > 0 && k + 1 < outer.size() && offset[k].z > t && offset[k].z < h) {
      RZ c = outer[k - 1], d = outer[k], e = outer[k + 1];
      double d1r = d.r - c.r, d1z = d.z - c.z, d2r = e.r - d.r, d2z = e.z - d.z;
      double l1 = std::hypot(d1r, d1z), l2 = std::hypot(d2r, d2z);
      double turn = std::asin(std::clamp((d1r * d2z - d1z * d2r) / (l1 * l2), -1.0, 1.0));
      if (turn / (0.5 * (l1 + l2)) * t > 0.9)
        throw GeometryError(
            fmt::format("{}: the profile bends too tightly near height {:.1f} mm for a {} mm wall; "
                        "smooth the profile or thin the wall",
                        p.name, outer[k].z, t));
    }
  }
  // Keep the part of the offset between the floor (z = t) and the rim (z = h).
  std::vector<RZ> inner;
  std::size_t k = 0;
  while (k < offset.size() && offset[k].z < t) ++k;
  if (k == offset.size())
    throw GeometryError(fmt::format("{}: the wall never rises above the floor", p.name));
  inner.push_back(k == 0 ? RZ{offset[0].r, t}
                         : lerp(offset[k - 1], offset[k],
                                (t - offset[k - 1].z) / (offset[k].z - offset[k - 1].z)));
  for (; k < offset.size() && offset[k].z < h; ++k)
    if (offset[k].z > inner.back().z) inner.push_back(offset[k]);
  inner.push_back(k == offset.size()
                      ? RZ{offset.back().r, h}
                      : lerp(offset[k - 1], offset[k],
                             (h - offset[k - 1].z) / (offset[k].z - offset[k - 1].z)));
  for (const RZ& q : inner)
    if (q.r < 0.5)
      throw GeometryError(
          fmt::format("{}: the inner wall reaches the axis at height {:.1f} mm; "
                      "widen the profile or thin the wall",
                      p.name, q.z));
  std::reverse(inner.begin(), inner.end());
  Meridian m;
  m.pieces[0] = {{0, 0}, outer.front()};
  m.pieces[1] = outer;
  m.pieces[2] = {outer.back(), inner.front()};
  m.pieces[3] = inner;
  m.pieces[4] = {inner.back(), {0, t}};
  return m;
}

double bump(double x, double width) {
  double half = 0.5 * width;
  return std::abs(x) >= half ? 0 : 0.5 * (1 + std::cos(std::numbers::pi * x / half));
}

// Radial depth of the decoration at angle theta and height z.
double groove_depth(const UrnProfile& p, double theta, double z) {
  double d = 0;
  for (const auto& g : p.grooves) d = std::max(d, g.depth * bump(z - g.height, g.width));
  for (const auto& w : p.waves)
    d = std::max(d,
                 w.depth * bump(z - w.height - w.amplitude * std::sin(w.count * theta), w.width));
  return d;
}

double length(const std::vector<RZ>& poly) {
  double s = 0;
  for (std::size_t i = 1; i < poly.size(); ++i) s += dist(poly[i - 1], poly[i]);
  return s;
}

// `segments` + 1 points evenly spaced by arc length, both ends included.
std::vector<RZ> resample(const std::vector<RZ>& poly, std::size_t segments) {
  double total = length(poly), walked = 0;
  std::vector<RZ> out{poly.front()};
  std::size_t i = 1;
  for (std::size_t s = 1; s < segments; ++s) {
    double target = total * double(s) / double(segments);
    while (i + 1 < poly.size() && walked + dist(poly[i - 1], poly[i]) < target)
      walked += dist(poly[i - 1], poly[i]), ++i;
    double seg = dist(poly[i - 1], poly[i]);
    out.push_back(
        lerp(poly[i - 1], poly[i], seg > 0 ? std::clamp((target - walked) / seg, 0.0, 1.0) : 0.0));
  }
  out.push_back(poly.back());
  return out;
}

// Splits `total` segments over the pieces in proportion to length (largest
// remainder), at least one each.
std::vector<std::size_t> allocate(const std::vector<double>& len, std::size_t total) {
  double sum = 0;
  for (double l : len) sum += l;
  std::vector<std::size_t> n(len.size(), 1);
  std::size_t left = total > len.size() ? total - len.size() : 0;
  std::vector<std::pair<double, std::size_t>> rem;
  std::size_t given = 0;
  for (std::size_t i = 0; i < len.size(); ++i) {
    double want = double(left) * len[i] / sum;
    auto whole = static_cast<std::size_t>(want);
    n[i] += whole;
    given += whole;
    rem.emplace_back(want - double(whole), i);
  }
  std::sort(rem.rbegin(), rem.rend());
  for (std::size_t i = 0; given < left; ++i, ++given) n[rem[i % rem.size()].second] += 1;
  return n;
}

double number(const nlohmann::json& j, const char* key, double fallback, const std::string& where) {
  if (!j.contains(key)) {
    if (std::isnan(fallback))
      throw ConfigError(fmt::format("{}: {} is missing; give it in millimetres", where, key));
    return fallback;
  }
  if (!j[key].is_number()) throw ConfigError(fmt::format("{}: {} must be a number", where, key));
  double v = j[key].get<double>();
  if (!std::isfinite(v)) throw ConfigError(fmt::format("{}: {} must be finite", where, key));
  return v;
}

}  // namespace

UrnProfile urn_profile_from_json(const nlohmann::json& j, const std::string& where) {
  if (!j.is_object())
    throw ConfigError(fmt::format("{}: expected a JSON object with a \"profile\" list", where));
  UrnProfile p;
  p.name = j.value("name", std::string("urn"));
  p.wall_thickness = number(j, "wall_thickness", 10, where);
  if (!(p.wall_thickness > 0))
    throw ConfigError(
        fmt::format("{}: wall_thickness = {} must be > 0 (millimetres)", where, p.wall_thickness));
  if (!j.contains("profile") || !j["profile"].is_array() || j["profile"].size() < 2)
    throw ConfigError(
        fmt::format("{}: profile must be a list of at least two [radius, height] points", where));
  const auto& pts = j["profile"];
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const auto& q = pts[i];
    if (!q.is_array() || q.size() != 2 || !q[0].is_number() || !q[1].is_number())
      throw ConfigError(
          fmt::format("{}: profile[{}] must be [radius, height] in millimetres", where, i));
    double r = q[0].get<double>(), z = q[1].get<double>();
    if (!(r > 0))
      throw ConfigError(fmt::format("{}: profile[{}] radius = {} must be > 0", where, i, r));
    if (i == 0 && z != 0)
      throw ConfigError(fmt::format("{}: profile[0] height = {} must be 0 (the foot)", where, z));
    if (i > 0 && !(z > p.outer.back().second))
      throw ConfigError(fmt::format(
          "{}: profile[{}] height = {} must be above the previous point's", where, i, z));
    p.outer.emplace_back(r, z);
  }
  if (!(p.height() > 2 * p.wall_thickness))
    throw ConfigError(fmt::format("{}: the pot ({} mm) must be taller than twice wall_thickness",
                                  where, p.height()));
  for (const auto& g : j.value("grooves", nlohmann::json::array())) {
    std::string at = where + ": grooves[]";
    UrnGroove u;
    u.height = number(g, "height", std::nan(""), at);
    u.width = number(g, "width", u.width, at);
    u.depth = number(g, "depth", u.depth, at);
    if (!(u.width > 0) || !(u.depth >= 0) || !(u.depth < p.wall_thickness))
      throw ConfigError(
          fmt::format("{}: grooves need width > 0 and 0 <= depth < wall_thickness", where));
    p.grooves.push_back(u);
  }
  for (const auto& w : j.value("waves", nlohmann::json::array())) {
    std::string at = where + ": waves[]";
    UrnWave u;
    u.height = number(w, "height", std::nan(""), at);
    u.amplitude = number(w, "amplitude", u.amplitude, at);
    u.count = static_cast<int>(number(w, "count", u.count, at));
    u.width = number(w, "width", u.width, at);
    u.depth = number(w, "depth", u.depth, at);
    if (!(u.width > 0) || !(u.depth >= 0) || !(u.depth < p.wall_thickness) || u.count < 0)
      throw ConfigError(fmt::format(
          "{}: waves need width > 0, count >= 0 and 0 <= depth < wall_thickness", where));
    p.waves.push_back(u);
  }
  return p;
}

UrnProfile read_urn_profile(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in)
    throw InputError(fmt::format("{}: cannot open the urn profile; check the path", path.string()));
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(
        fmt::format("{}: not valid JSON ({}); fix the syntax", path.string(), e.what()));
  }
  return urn_profile_from_json(j, path.string());
}

TriMesh make_urn(const UrnProfile& p, std::size_t target_triangles, UrnSurface surface) {
  Meridian m = build_meridian(p);
  // A scan sees only the base and the outer wall: the rest of the section goes.
  const int pieces = surface == UrnSurface::Outer ? 2 : 5;
  for (int i = pieces; i < 5; ++i) m.pieces[i].clear();
  std::vector<double> len;
  double rmax = 0;
  for (int i = 0; i < pieces; ++i) len.push_back(length(m.pieces[i]));
  for (const RZ& q : m.pieces[Meridian::kOuter]) rmax = std::max(rmax, q.r);
  double total_len = 0;
  for (double l : len) total_len += l;
  // T = 2 N (S - 1) for N angular and S meridian segments; make both spacings alike.
  double half = std::max(100.0, 0.5 * double(target_triangles));
  auto n_ang = static_cast<std::size_t>(
      std::max(8.0, std::round(std::sqrt(half * 2 * std::numbers::pi * rmax / total_len))));
  auto segs = static_cast<std::size_t>(std::max(6.0, std::round(half / double(n_ang)))) + 1;
  auto per_piece = allocate(len, segs);

  struct Ring {
    RZ q;
    bool outer;
  };
  std::vector<Ring> rings;  // meridian points from the base pole to the floor pole
  for (int i = 0; i < pieces; ++i) {
    auto pts = resample(m.pieces[i], per_piece[static_cast<std::size_t>(i)]);
    for (std::size_t k = (i == 0 ? 0 : 1); k < pts.size(); ++k)
      rings.push_back({pts[k], i == Meridian::kOuter});
  }
  TriMesh mesh;
  // The solid ends in a pole on the floor; the outer surface at the open rim.
  const std::size_t last = surface == UrnSurface::Outer ? rings.size() : rings.size() - 1;
  auto n32 = static_cast<std::uint32_t>(n_ang);
  mesh.vertices.push_back({0, 0, rings[0].q.z});
  for (std::size_t i = 1; i < last; ++i)
    for (std::size_t j = 0; j < n_ang; ++j) {
      double theta = 2 * std::numbers::pi * double(j) / double(n_ang);
      double r = rings[i].q.r - (rings[i].outer ? groove_depth(p, theta, rings[i].q.z) : 0);
      mesh.vertices.push_back({r * std::cos(theta), r * std::sin(theta), rings[i].q.z});
    }
  if (surface == UrnSurface::Solid) mesh.vertices.push_back({0, 0, rings[last].q.z});
  const auto top = static_cast<std::uint32_t>(mesh.vertices.size() - 1);
  auto v = [&](std::size_t i, std::uint32_t j) {
    return static_cast<std::uint32_t>(1 + (i - 1) * n_ang) + j % n32;
  };
  // Normal cross(angular, meridian) points out of the section, i.e. outward.
  for (std::uint32_t j = 0; j < n32; ++j) mesh.triangles.push_back({v(1, j), 0, v(1, j + 1)});
  for (std::size_t i = 1; i + 1 < last; ++i)
    for (std::uint32_t j = 0; j < n32; ++j) {
      mesh.triangles.push_back({v(i, j), v(i, j + 1), v(i + 1, j)});
      mesh.triangles.push_back({v(i + 1, j), v(i, j + 1), v(i + 1, j + 1)});
    }
  if (surface == UrnSurface::Solid)
    for (std::uint32_t j = 0; j < n32; ++j)
      mesh.triangles.push_back({v(last - 1, j), v(last - 1, j + 1), top});
  return mesh;
}

double urn_volume(const UrnProfile& p) {
  Meridian m = build_meridian(p);
  const int angles = p.waves.empty() ? 1 : 2880;
  double v = 0;
  for (int a = 0; a < angles; ++a) {
    double theta = 2 * std::numbers::pi * a / angles;
    // Region integral of r dr dz as the boundary integral of r^2/2 dz (Green).
    double area = 0;
    RZ prev = m.pieces[0][0];
    for (int i = 0; i < 5; ++i)
      for (RZ q : m.pieces[i]) {
        if (i == Meridian::kOuter) q.r -= groove_depth(p, theta, q.z);
        area += (q.z - prev.z) * (prev.r * prev.r + prev.r * q.r + q.r * q.r) / 6;
        prev = q;
      }
    v += area * 2 * std::numbers::pi / angles;
  }
  return v;
}

}  // namespace sherd
