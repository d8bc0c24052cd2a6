#include "sherd/verify/magnet_check.h"

#include <fmt/format.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <numbers>

namespace sherd {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

//! Length of material (between entering and leaving hits) within [lo, hi].
double material(const std::vector<double>& hits, double lo, double hi) {
  double len = 0;
  for (std::size_t i = 0; i + 1 < hits.size(); i += 2)
    len += std::max(0.0, std::min(hi, hits[i + 1]) - std::max(lo, hits[i]));
  return len;
}

using Tri2 = std::array<std::array<double, 2>, 3>;

//! Integral over the 2D triangle of f(x, y), which returns an array of N
//! values: s x s sub-triangles, three interior points each.
template <std::size_t N, class F>
std::array<double, N> integrate(const Tri2& t, int s, F&& f) {
  auto at = [&](double a, double b) {  // barycentric a, b along edges 0-1, 0-2
    return std::array<double, 2>{t[0][0] + a * (t[1][0] - t[0][0]) + b * (t[2][0] - t[0][0]),
                                 t[0][1] + a * (t[1][1] - t[0][1]) + b * (t[2][1] - t[0][1])};
  };
  const double area = std::abs((t[1][0] - t[0][0]) * (t[2][1] - t[0][1]) -
                               (t[2][0] - t[0][0]) * (t[1][1] - t[0][1])) /
                      2;
  const double sub = area / (s * s);
  std::array<double, N> sum{};
  for (int i = 0; i < s; ++i)
    for (int j = 0; i + j < s; ++j)
      for (int up = 0; up < (i + j + 1 < s ? 2 : 1); ++up) {
        std::array<std::array<double, 2>, 3> c;
        if (up == 0)
          c = {at(double(i) / s, double(j) / s), at(double(i + 1) / s, double(j) / s),
               at(double(i) / s, double(j + 1) / s)};
        else
          c = {at(double(i + 1) / s, double(j) / s), at(double(i + 1) / s, double(j + 1) / s),
               at(double(i) / s, double(j + 1) / s)};
        // Interior points (1/6, 1/6, 2/3) of each sub-triangle: exact for quadratics and never on
        // an edge, where the integrand jumps (the hole wall).
        for (int k = 0; k < 3; ++k) {
          const auto& p = c[k];
          const auto& q = c[(k + 1) % 3];
          const auto& r = c[(k + 2) % 3];
          const std::array<double, N> v =
              f((p[0] + q[0]) / 6 + 2 * r[0] / 3, (p[1] + q[1]) / 6 + 2 * r[1] / 3);
          for (std::size_t n = 0; n < N; ++n) sum[n] += sub / 3 * v[n];
        }
      }
  return sum;
}

}  // namespace

PointSet::PointSet(const std::vector<Vec3>& points) : points_(points.begin(), points.end()) {}

bool PointSet::contains(const Vec3& p) const { return points_.count(p) > 0; }

std::size_t PointSet::Hash::operator()(const Vec3& p) const {
  auto bits = [](double v) {
    std::uint64_t b;
    std::memcpy(&b, &v, sizeof b);
    return b;
  };
  std::uint64_t h = bits(p.x) * 0x9E3779B97F4A7C15ull;
  h ^= bits(p.y) + 0x7F4A7C159E3779B9ull + (h << 6) + (h >> 2);
  h ^= bits(p.z) + 0x94D049BB133111EBull + (h << 6) + (h >> 2);
  return static_cast<std::size_t>(h ^ (h >> 31));
}

HoleVolumes measure_hole(const Bvh& before, const Bvh& after, const HoleCylinder& h, int sides,
                         std::optional<double> before_clearance) {
  const DiscFrame f = disc_frame(h.axis);
  const double rho = prism_radius(h.radius, sides), rho2 = rho + 1;
  const double lo = h.r0 - 3, top = h.r1 + 3;
  HoleVolumes v;
  // Along the axis through each sample point: what the shell holds within
  // the hole's depth (designed) and what the piece lacks near it (removed).
  // Inside the prism both vary smoothly with the curved inner face, so 12
  // points per fan triangle are plenty; the rim, where nothing should be
  // missing, gets 3 per triangle.
  // Every sample line starts within rho2 of O, in the plane through O across
  // the axis, and `after` holds less than `before`: with no material that near
  // O, each line is cast from its start only (lo > 0: the hole lies beyond O).
  // A hole along a face normal (origin not O) casts whole lines.
  const bool radial = norm(h.origin) < 1e-12;
  const double o_clearance = !radial            ? -1
                             : before_clearance ? *before_clearance
                                                : clearance_at_origin(before);
  const bool clear = radial && lo > 0 && o_clearance > rho2 + 1;
  // All the lines run within rho2 of the axis, from O's plane (clear) or from
  // 1e4 back (line_hits): cast them in the triangles near the axis only.
  const Vec3 start = clear ? Vec3{0, 0, 0} : h.origin - 1e4 * h.axis;
  const double reach = rho2 * (1 + 1e-9) + 1e-9;
  const Bvh before_near = near_ray(before, start, h.axis, reach),
            after_near = near_ray(after, start, h.axis, reach);
  auto sample = [&](double x, double y) {
    const Vec3 o = h.origin + x * f.u + y * f.w;
    const std::vector<double> b = line_hits_beyond(before_near, o, h.axis, clear);
    return std::array<double, 2>{
        material(b, h.r0, h.r1),
        material(b, lo, top) - material(line_hits_beyond(after_near, o, h.axis, clear), lo, top)};
  };
  for (int j = 0; j < sides; ++j) {
    const double a0 = 2 * std::numbers::pi * j / sides, a1 = 2 * std::numbers::pi * (j + 1) / sides;
    const std::array<double, 2> p0{rho * std::cos(a0), rho * std::sin(a0)},
        p1{rho * std::cos(a1), rho * std::sin(a1)};
    const std::array<double, 2> q0{rho2 * std::cos(a0), rho2 * std::sin(a0)},
        q1{rho2 * std::cos(a1), rho2 * std::sin(a1)};
    const auto inner = integrate<2>(Tri2{{{0, 0}, p0, p1}}, 2, sample);
    v.designed += inner[0];
    v.removed += inner[1] + integrate<2>(Tri2{{p0, q0, q1}}, 1, sample)[1] +
                 integrate<2>(Tri2{{p0, q1, p1}}, 1, sample)[1];
  }
  return v;
}

namespace {

// Whether v lies on a face of a handover box: inside it (within `wall` of its walls, `radial`
// of its radii) and that near one of its faces.
bool on_box(const MagnetCheckOptions::Box& box, const Vec3& v, double wall, double radial) {
  const std::size_t n = box.outline.size();
  if (n < 3) return false;
  const double r = norm(v);
  if (r < box.r0 - radial || r > box.r1 + radial) return false;
  bool near = std::abs(r - box.r0) <= radial || std::abs(r - box.r1) <= radial;
  for (std::size_t k = 0; k < n; ++k) {
    const Vec3 w = cross(box.outline[k], box.outline[(k + 1) % n]);
    if (norm(w) <= 0) continue;
    const double d = dot(normalized(w), v);
    if (d < -wall) return false;
    near = near || d <= wall;
  }
  return near;
}

}  // namespace

MagnetCheck check_magnets(const std::string& name, const TriMesh& piece, const Bvh& shell,
                          const std::vector<Vec3>& outline, double kerf,
                          const std::vector<HoleCylinder>& holes,
                          const std::vector<HoleCylinder>& core_holes, const MagnetOptions& opt,
                          const MagnetCheckOptions& check) {
  MagnetCheck out;
  out.name = name;
  out.planned = static_cast<int>(holes.size());
  const Bvh piece_bvh = build_bvh(piece);
  const int n = opt.sides;
  const double shell_clearance = check.shell_clearance_at_origin ? *check.shell_clearance_at_origin
                                                                 : clearance_at_origin(shell);
  for (std::size_t hi = 0; hi < holes.size(); ++hi) {
    const HoleCylinder& h = holes[hi];
    HoleMeasure m;
    const HoleVolumes v = measure_hole(shell, piece_bvh, h, n, shell_clearance);
    m.designed_volume = v.designed, m.removed_volume = v.removed;
    const DiscFrame f = disc_frame(h.axis);
    const double rho = prism_radius(h.radius, n);
    // The lines below start within rho + 0.5 of the hole's origin: from O's
    // plane when that is O and clear of the shell, else whole lines.
    const bool clear = norm(h.origin) < 1e-12 && shell_clearance > rho + 1;
    std::vector<double> axis = line_hits_beyond(shell, h.origin, h.axis, clear);
    double face = h.r0;
    for (double t : axis)
      if (t > h.r0) {
        face = t;
        break;
      }
    m.nominal_volume = std::numbers::pi * h.radius * h.radius * (h.r1 - face);
    m.edge_distance = std::min(distance_to_walls(outline, h.origin + face * h.axis),
                               distance_to_walls(outline, h.origin + h.r1 * h.axis)) -
                      rho;
    std::vector<double> ph = line_hits_beyond(piece_bvh, h.origin, h.axis, clear);
    m.skin = -1;
    for (std::size_t i = 0; i + 1 < ph.size(); i += 2)
      if (ph[i + 1] > h.r1) {
        m.skin = ph[i + 1] - std::max(ph[i], h.r1);
        break;
      }
    // The depth as printed: from the face (the shell, on the axis) to the
    // piece's material at the bottom of the hole.
    for (std::size_t i = 0; i + 1 < ph.size(); i += 2)
      if (ph[i + 1] > face + 1e-6) {
        m.depth = ph[i] - face;
        break;
      }
    for (int j = 0; j < 16; ++j) {
      const double a = 2 * std::numbers::pi * (j + 0.5) / 16;
      const Vec3 o = h.origin + (rho + 0.5) * (std::cos(a) * f.u + std::sin(a) * f.w);
      if (material(line_hits_beyond(piece_bvh, o, h.axis, clear), h.r0, h.r1) <= 0)
        ++m.open_rim_lines;
    }
    const Vec3 at_face = h.origin + face * h.axis;
    for (const HoleCylinder& c : core_holes)
      if (dot(c.axis, h.axis) > 0.9) {
        const Vec3 q = at_face - c.origin;
        const double off = norm(q - dot(q, c.axis) * c.axis);
        if (m.core_offset < 0 || off < m.core_offset) m.core_offset = off;
      }
    m.found = m.designed_volume > 0 && std::abs(m.removed_volume - m.designed_volume) <=
                                           check.volume_tolerance * m.designed_volume;
    const std::string label = fmt::format("{} hole {}", name, hi + 1);
    if (!m.found)
      out.problems.push_back(
          fmt::format("{}: removed {:.2f} mm³, designed {:.2f} mm³ (more than {:.0f} % apart)",
                      label, m.removed_volume, m.designed_volume, 100 * check.volume_tolerance));
    if (m.edge_distance < opt.edge_margin + kerf / 2 - 1e-6)
      out.problems.push_back(fmt::format("{}: {:.2f} mm from a fracture edge, need {}", label,
                                         m.edge_distance, opt.edge_margin + kerf / 2));
    if (m.skin < opt.skin - 0.01)
      out.problems.push_back(
          fmt::format("{}: {:.2f} mm of skin beyond the bottom, need {}", label, m.skin, opt.skin));
    const double want = opt.height + opt.depth_clearance;
    if (m.depth < want - 0.05)
      out.problems.push_back(fmt::format(
          "{}: {:.2f} mm deep below the face, need {:.1f}: the magnet would stand proud", label,
          m.depth, want));
    else if (m.depth > want + kDepthTolerance)
      out.problems.push_back(
          fmt::format("{}: {:.2f} mm deep below the face, need {:.1f} to {:.1f}: the magnet "
                      "would sit {:.1f} mm behind the face and hold weakly",
                      label, m.depth, want, want + kDepthTolerance, m.depth - opt.height));
    if (m.open_rim_lines > 0)
      out.problems.push_back(
          fmt::format("{}: no material beside the hole on {} of 16 lines (breaks out)", label,
                      m.open_rim_lines));
    if (m.core_offset < 0 || m.core_offset > check.axis_tolerance)
      out.problems.push_back(
          m.core_offset < 0 ? fmt::format("{}: no core hole on its radial line", label)
                            : fmt::format("{}: nearest core hole axis {:.3f} mm away, need <= {}",
                                          label, m.core_offset, check.axis_tolerance));
    if (m.found) ++out.found;
    out.holes.push_back(m);
  }
  // Every vertex must lie on the shell, a fracture wall (kerf slabs and posts), a planned hole or
  // an allowed region.
  const double wall = kerf / 2 / std::cos(std::numbers::pi / 12) + check.surface_tolerance;
  for (const Vec3& v : piece.vertices) {
    bool ok = false;
    for (const HoleCylinder& h : holes) {
      const Vec3 q = v - h.origin;
      const double t = dot(q, h.axis);
      ok |= t >= h.r0 - check.surface_tolerance && t <= h.r1 + check.surface_tolerance &&
            norm(q - t * h.axis) <= prism_radius(h.radius, n) + check.surface_tolerance;
    }
    for (const auto& [c, r] : check.allowed) ok |= distance(v, c) <= r;
    if (!ok && distance_to_walls(outline, v) <= wall) ok = true;
    for (const auto& other : check.also_in)
      if (!ok && distance_to_walls(other, v) <= wall) ok = true;
    for (const auto& box : check.boxes)
      if (!ok) ok = on_box(box, v, wall, check.surface_tolerance);
    if (!ok && check.shell_vertices && check.shell_vertices->contains(v)) ok = true;  // distance 0
    if (!ok && distance_to_surface(shell, v) <= check.surface_tolerance) ok = true;
    if (!ok) ++out.unexplained_vertices;
  }
  if (out.unexplained_vertices > 0)
    out.problems.push_back(fmt::format(
        "{}: {} vertices lie on no shell face, wall or planned hole (an unplanned hole?)", name,
        out.unexplained_vertices));
  return out;
}

std::vector<double> core_hole_depths(const std::vector<HoleCylinder>& core_holes,
                                     const TriMesh& core_surface, const TriMesh& core) {
  const Bvh before = build_bvh(core_surface), after = build_bvh(core);
  std::vector<double> out;
  for (const HoleCylinder& h : core_holes) {
    // The core's face: the last exit of its surface below the hole's top; the
    // bottom: the last exit of the printed core below that face.
    auto last_exit_below = [&](const Bvh& b, double limit) {
      const std::vector<double> t = line_hits(b, h.origin, h.axis);
      double best = -kInf;
      for (std::size_t j = 1; j < t.size(); j += 2)
        if (t[j] < limit) best = t[j];
      return best;
    };
    const double face = last_exit_below(before, h.r1);
    const double bottom = last_exit_below(after, face + 1e-6);
    out.push_back(face > -kInf && bottom > -kInf && face - bottom > 1e-6 ? face - bottom : -1);
  }
  return out;
}

std::vector<std::string> check_core_holes(const std::vector<HoleCylinder>& core_holes,
                                          const MagnetOptions& opt) {
  std::vector<std::string> problems;
  for (std::size_t i = 0; i < core_holes.size(); ++i) {
    const HoleCylinder& h = core_holes[i];
    const std::vector<Vec3> pts = hole_prism_points(h, opt.sides);
    if (opt.spindle_diameter > 0) {
      // Every point of the prism lies within rho of its axis segment.
      const double near = distance_to_z_axis(h) - prism_radius(h.radius, opt.sides);
      if (near < opt.spindle_diameter / 2)
        problems.push_back(
            fmt::format("core hole {}: opens into the spindle hole ({:.2f} mm from the axis, "
                        "spindle radius {})",
                        i + 1, near, opt.spindle_diameter / 2));
    }
    for (int k = 0; k < opt.sections; ++k) {
      const double a = 2 * std::numbers::pi * k / opt.sections;
      const Vec3 along{std::cos(a), std::sin(a), 0}, nrm{-std::sin(a), std::cos(a), 0};
      double lo = kInf, hi = -kInf, reach = -kInf;
      for (const Vec3& p : pts)
        lo = std::min(lo, dot(p, nrm)), hi = std::max(hi, dot(p, nrm)),
        reach = std::max(reach, dot(p, along));
      if (reach > 0 && lo < 0 && hi > 0)
        problems.push_back(fmt::format("core hole {}: crosses the section cut at {:.0f} deg", i + 1,
                                       360.0 * k / opt.sections));
    }
  }
  return problems;
}

}  // namespace sherd
