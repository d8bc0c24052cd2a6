#include "sherd/puzzle/handover.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <optional>
#include <utility>

#include "sherd/mesh/measure.h"
#include "sherd/mesh/raycast.h"
#include "sherd/mesh/topology.h"
#include "sherd/puzzle/sector.h"

namespace sherd {
namespace {

using Point2 = std::pair<double, double>;

double triangle_area(const TriMesh& m, const std::array<std::uint32_t, 3>& t) {
  return 0.5 *
         norm(cross(m.vertices[t[1]] - m.vertices[t[0]], m.vertices[t[2]] - m.vertices[t[0]]));
}

// The fragment across piece i's wall (a, b) at direction u, -1: none.
int across(const std::vector<std::vector<Vec3>>& outlines, int i, const Vec3& n_wall,
           const Vec3& u) {
  for (int j = 0; j < static_cast<int>(outlines.size()); ++j) {
    if (j == i) continue;
    const auto& o = outlines[j];
    for (std::size_t e = 0; e < o.size(); ++e) {
      const Vec3 &c = o[e], &d = o[(e + 1) % o.size()];
      const Vec3 x = cross(c, d);
      if (norm(x) <= 0) continue;
      const Vec3 n = normalized(x);
      if (dot(n, n_wall) > -1 + 1e-6) continue;  // not the same great circle, run the other way
      if (dot(cross(c, u), n) >= -1e-9 && dot(cross(u, d), n) >= -1e-9) return j;
    }
  }
  return -1;
}

// Points on the triangles that meet the box [lo, hi], at most `spacing` apart.
std::vector<Vec3> dense_samples(const TriMesh& m, double spacing, const Vec3& lo, const Vec3& hi) {
  std::vector<Vec3> out;
  for (const auto& t : m.triangles) {
    const Vec3 &a = m.vertices[t[0]], &b = m.vertices[t[1]], &c = m.vertices[t[2]];
    bool meets = true;
    for (int k = 0; k < 3; ++k)
      meets =
          meets && std::max({a[k], b[k], c[k]}) >= lo[k] && std::min({a[k], b[k], c[k]}) <= hi[k];
    if (!meets) continue;
    const double longest = std::max({distance(a, b), distance(b, c), distance(c, a)});
    const int n = std::max(1, std::min(200, static_cast<int>(std::ceil(longest / spacing))));
    for (int x = 0; x <= n; ++x)
      for (int y = 0; x + y <= n; ++y) {
        const double s = double(x) / n, w = double(y) / n;
        out.push_back(a * (1 - s - w) + b * s + c * w);
      }
  }
  return out;
}

// Distance between two triangles that do not cross each other (the faces of two separate
// parts of a solid): the least of their corners' distances to the other and their edges'.
double triangle_distance(const std::array<Vec3, 3>& x, const std::array<Vec3, 3>& y) {
  double d = 1e300;
  for (int k = 0; k < 3; ++k) {
    d = std::min(d, distance(x[k], closest_on_triangle(x[k], y[0], y[1], y[2])));
    d = std::min(d, distance(y[k], closest_on_triangle(y[k], x[0], x[1], x[2])));
    for (int m = 0; m < 3; ++m)
      d = std::min(d, segment_distance(x[k], x[(k + 1) % 3], y[m], y[(m + 1) % 3]));
  }
  return d;
}

// Distance between boxes [alo, ahi] and [blo, bhi] (0 when they meet).
double box_distance(const Vec3& alo, const Vec3& ahi, const Vec3& blo, const Vec3& bhi) {
  double s = 0;
  for (int k = 0; k < 3; ++k) {
    const double g = std::max({0.0, blo[k] - ahi[k], alo[k] - bhi[k]});
    s += g * g;
  }
  return std::sqrt(s);
}

}  // namespace

double surface_gap(const Bvh& to, const TriMesh& other, const Vec3& lo, const Vec3& hi,
                   double cap) {
  double best = cap;
  if (to.empty()) return best;
  std::vector<std::uint32_t> stack;
  for (const auto& t : other.triangles) {
    const std::array<Vec3, 3> x{other.vertices[t[0]], other.vertices[t[1]], other.vertices[t[2]]};
    Vec3 tlo = x[0], thi = x[0];
    for (int k = 0; k < 3; ++k)
      for (const Vec3& v : x) tlo[k] = std::min(tlo[k], v[k]), thi[k] = std::max(thi[k], v[k]);
    if (box_distance(tlo, thi, lo, hi) > 0) continue;
    stack.assign(1, 0);
    while (!stack.empty()) {
      const Bvh::Node& n = to.nodes[stack.back()];
      stack.pop_back();
      if (box_distance(tlo, thi, n.lo, n.hi) >= best) continue;
      if (n.count == 0) {
        stack.push_back(n.first);
        stack.push_back(n.first + 1);
        continue;
      }
      for (std::uint32_t i = n.first; i < n.first + n.count; ++i)
        best = std::min(best, triangle_distance(x, {to.tris[i].a, to.tris[i].b, to.tris[i].c}));
    }
  }
  return best;
}

std::optional<TriMesh> grown_part(const TriMesh& part, double by) {
  const double sign = signed_volume(part) >= 0 ? 1 : -1;
  std::vector<std::vector<Vec3>> around(part.vertices.size());  // unit normals of its faces
  for (const auto& t : part.triangles) {
    const Vec3 n = cross(part.vertices[t[1]] - part.vertices[t[0]],
                         part.vertices[t[2]] - part.vertices[t[0]]) *
                   sign;
    if (norm(n) <= 0) continue;
    for (int k = 0; k < 3; ++k) around[t[k]].push_back(normalized(n));
  }
  TriMesh out = part;
  for (std::size_t v = 0; v < out.vertices.size(); ++v) {
    // The shortest move d with n.d >= 1 for the normal n of every face around the vertex: the
    // least one over the active sets of one, two or three faces (the nearest point of that
    // polyhedron to 0). Every face then moves out by `by` at least, a knife edge's tip (a
    // fracture wall grazing the surface) by 1 / sin(half its angle) times that.
    const std::vector<Vec3>& n = around[v];
    if (n.empty()) return std::nullopt;
    auto feasible = [&](const Vec3& d) {
      return std::all_of(n.begin(), n.end(), [&](const Vec3& m) { return dot(m, d) >= 1 - 1e-9; });
    };
    double best = kMaxLean * kMaxLean;
    std::optional<Vec3> move;
    auto consider = [&](const Vec3& d) {
      if (squared_norm(d) <= best && feasible(d)) best = squared_norm(d), move = d;
    };
    for (std::size_t i = 0; i < n.size(); ++i) {
      consider(n[i]);
      for (std::size_t j = i + 1; j < n.size(); ++j) {
        const double c = dot(n[i], n[j]);
        if (c > -1 + 1e-12) consider((n[i] + n[j]) / (1 + c));
        for (std::size_t k = j + 1; k < n.size(); ++k) {
          // d = (b x c + c x a + a x b) / det solves a.d = b.d = c.d = 1.
          const double det = dot(n[i], cross(n[j], n[k]));
          if (std::abs(det) > 1e-9)
            consider((cross(n[j], n[k]) + cross(n[k], n[i]) + cross(n[i], n[j])) / det);
        }
      }
    }
    if (!move) return std::nullopt;
    out.vertices[v] += *move * by;
  }
  return out;
}

SectorGeometry box_geometry(const HandoverBox& box) {
  SectorOptions so;
  so.r_near = box.r0;
  so.r_far = box.r1;
  so.max_cap_edge_deg = kHandoverCapEdgeDeg;
  return sector_geometry(box.outline, so);
}

bool in_convex_cone(const std::vector<Vec3>& outline, const Vec3& d) {
  for (std::size_t e = 0; e < outline.size(); ++e)
    if (dot(cross(outline[e], outline[(e + 1) % outline.size()]), d) < 0) return false;
  return !outline.empty();
}

bool hands_over_magnet(const Handover& h, const Magnet& m, const Bvh* region) {
  const Vec3 axis = hole_axis(m);
  const Vec3 centre = m.piece_face_r * m.direction;
  const auto [u, w] = disc_frame(axis);
  std::vector<Vec3> disc{centre};
  for (int k = 0; k < 8; ++k) {
    const double a = 2 * std::numbers::pi * k / 8;
    disc.push_back(centre + m.hole_diameter / 2 * (std::cos(a) * u + std::sin(a) * w));
  }
  for (const HandoverBox& b : h.boxes)
    for (const Vec3& p : disc) {
      const double r = norm(p);
      if (r >= b.r0 && r <= b.r1 && in_convex_cone(b.outline, p)) return true;
    }
  // A part in its own grown surface: the disc's points 0.5 mm into the material.
  if (!h.region_mesh.triangles.empty()) {
    std::optional<Bvh> built;
    if (!region) region = &built.emplace(build_bvh(h.region_mesh));
    for (const Vec3& p : disc)
      if (is_inside(*region, p + 0.5 * axis)) return true;
  }
  return false;
}

std::vector<Handover> find_handovers(const std::vector<std::vector<Vec3>>& outlines,
                                     const std::vector<TriMesh>& pieces, double min_volume,
                                     std::vector<std::string>* notes,
                                     const std::vector<bool>& may_give) {
  std::vector<Handover> out;
  auto note = [&](std::string line) {
    if (notes) notes->push_back(std::move(line));
  };
  const int count = static_cast<int>(std::min(outlines.size(), pieces.size()));
  // Each neighbour's main body (its largest part, which it keeps), built when first needed:
  // a loose part joins a neighbour only where it meets that body.
  std::map<int, Bvh> bodies;
  auto body = [&](int j) -> const Bvh& {
    auto it = bodies.find(j);
    if (it != bodies.end()) return it->second;
    std::vector<TriMesh> parts = split_components(pieces[j]);
    std::size_t largest = 0;
    for (std::size_t k = 1; k < parts.size(); ++k)
      if (std::abs(signed_volume(parts[k])) > std::abs(signed_volume(parts[largest]))) largest = k;
    return bodies.emplace(j, build_bvh(parts.empty() ? TriMesh{} : parts[largest])).first->second;
  };
  for (int i = 0; i < count; ++i) {
    if (pieces[i].triangles.empty()) continue;
    if (i < static_cast<int>(may_give.size()) && !may_give[i]) continue;
    std::vector<TriMesh> parts;
    for (TriMesh& part : split_components(pieces[i]))
      if (std::abs(signed_volume(part)) >= min_volume) parts.push_back(std::move(part));
    if (parts.size() < 2) continue;
    std::vector<double> volume;
    for (const auto& p : parts) volume.push_back(std::abs(signed_volume(p)));
    const std::size_t main =
        static_cast<std::size_t>(std::max_element(volume.begin(), volume.end()) - volume.begin());
    const auto& outline = outlines[i];
    for (std::size_t l = 0; l < parts.size(); ++l) {
      if (l == main) continue;
      const TriMesh& part = parts[l];
      const std::string what =
          fmt::format("a loose part of {:.1f} cm³ of piece {}", volume[l] / 1000, i + 1);
      // The neighbour: the piece across the walls this part lies on, by area.
      std::map<int, double> contact;
      const double scale = std::max(1.0, std::sqrt(squared_norm(part.vertices.front())));
      const double tol = 1e-4 * scale + 1e-3;
      for (std::size_t e = 0; e < outline.size(); ++e) {
        const Vec3 x = cross(outline[e], outline[(e + 1) % outline.size()]);
        if (norm(x) <= 0) continue;
        const Vec3 n = normalized(x);
        for (const auto& t : part.triangles) {
          const Vec3 &a = part.vertices[t[0]], &b = part.vertices[t[1]], &c = part.vertices[t[2]];
          if (std::abs(dot(a, n)) > tol || std::abs(dot(b, n)) > tol || std::abs(dot(c, n)) > tol)
            continue;
          const int j = across(outlines, i, n, normalized(a + b + c));
          if (j >= 0 && j < count && !pieces[j].triangles.empty() &&
              distance_to_surface(body(j), (a + b + c) / 3) <= tol)
            contact[j] += triangle_area(part, t);
        }
      }
      if (contact.empty()) {
        note(what + " touches no neighbouring piece's main body: it stays");
        continue;
      }
      const int to =
          std::max_element(contact.begin(), contact.end(), [](const auto& a, const auto& b) {
            return a.second < b.second;
          })->first;
      // The box: a convex outline around the part's directions, its radii around its own.
      Vec3 sum;
      double rmin = 1e300, rmax = 0;
      for (const Vec3& v : part.vertices) {
        const double r = norm(v);
        if (r <= 0) continue;
        sum += v / r;
        rmin = std::min(rmin, r);
        rmax = std::max(rmax, r);
      }
      if (norm(sum) <= 0) continue;
      const Vec3 c = normalized(sum);
      const auto [e1, e2] = disc_frame(c);
      bool wide = false;
      for (const Vec3& v : part.vertices) {
        const double h = dot(v, c) / std::max(norm(v), 1e-12);
        if (h < 0.3) {
          wide = true;
          break;
        }
      }
      if (wide) {
        note(what + " spans too wide a cone from O: it stays");
        continue;
      }
      // Dense samples of the part, and of the rest of the piece near it.
      Vec3 lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
      for (const Vec3& v : part.vertices)
        for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], v[k]), hi[k] = std::max(hi[k], v[k]);
      std::vector<Vec3> mine = dense_samples(part, kSampleSpacing, lo, hi), others;
      // "Near" is near any box the part may get: a box runs along the rays of a column from
      // its least radius, so it reaches in towards O beyond the part's own box (a part that
      // slants outward: at the near end of a column the part is on one side, the rest of the
      // piece may lie on the other, far from the part). Each vertex pulled in to the part's
      // least radius (less the margin) spans that; the columns widen by the margin at each.
      Vec3 near_lo = lo, near_hi = hi;
      const double r_in = 0.9 * std::max(rmin - kBoxMargin, 0.0);  // 0.9: the flat near cap
      for (const Vec3& v : part.vertices) {
        const double r = norm(v);
        if (r <= 0) continue;
        const Vec3 in = v * (r_in / r);
        for (int k = 0; k < 3; ++k)
          near_lo[k] = std::min(near_lo[k], in[k]), near_hi[k] = std::max(near_hi[k], in[k]);
      }
      const double grow = 5 + kBoxMargin * rmax / std::max(rmin, 1e-3);
      for (std::size_t k = 0; k < parts.size(); ++k)
        if (k != l) {
          std::vector<Vec3> s =
              dense_samples(parts[k], kSampleSpacing, near_lo - Vec3{grow, grow, grow},
                            near_hi + Vec3{grow, grow, grow});
          others.insert(others.end(), s.begin(), s.end());
        }
      // Boxes over columns of a quadtree on the part's directions (gnomonic, around c):
      // each column's box runs from the part's least to its largest radius in it, and a
      // column that would hold some of the rest of the piece is split in four.
      auto gnomonic = [&](const Vec3& p) {
        return Point2{dot(p, e1) / dot(p, c), dot(p, e2) / dot(p, c)};
      };
      std::vector<Point2> mine_uv, others_uv;
      Point2 uv_lo{1e300, 1e300}, uv_hi{-1e300, -1e300};
      for (const Vec3& p : mine) {
        mine_uv.push_back(gnomonic(p));
        uv_lo = {std::min(uv_lo.first, mine_uv.back().first),
                 std::min(uv_lo.second, mine_uv.back().second)};
        uv_hi = {std::max(uv_hi.first, mine_uv.back().first),
                 std::max(uv_hi.second, mine_uv.back().second)};
      }
      for (const Vec3& p : others)
        others_uv.push_back(dot(p, c) > 0 ? gnomonic(p) : Point2{1e300, 1e300});
      Handover h;
      h.from = i;
      h.to = to;
      h.volume = volume[l];
      bool placed = true;
      struct Cell {
        double u0, u1, v0, v1;
        int depth;
        std::vector<int> mine, others;
      };
      std::vector<Cell> todo;
      {
        Cell root{uv_lo.first, uv_hi.first, uv_lo.second, uv_hi.second, 0, {}, {}};
        for (int k = 0; k < static_cast<int>(mine.size()); ++k) root.mine.push_back(k);
        for (int k = 0; k < static_cast<int>(others.size()); ++k) root.others.push_back(k);
        todo.push_back(std::move(root));
      }
      const double margin = kBoxMargin;
      while (!todo.empty() && placed) {
        Cell cell = std::move(todo.back());
        todo.pop_back();
        if (cell.mine.empty()) continue;
        double rlo = 1e300, rhi = 0;
        for (int k : cell.mine) {
          const double r = norm(mine[k]);
          rlo = std::min(rlo, r);
          rhi = std::max(rhi, r);
        }
        const double d = margin / rlo;
        const double u0 = cell.u0 - d, u1 = cell.u1 + d, v0 = cell.v0 - d, v1 = cell.v1 + d;
        HandoverBox box;
        for (const Point2& q : {Point2{u0, v0}, Point2{u1, v0}, Point2{u1, v1}, Point2{u0, v1}})
          box.outline.push_back(normalized(c + e1 * q.first + e2 * q.second));
        // The rest of the piece in the grown column: none may lie between the part's radii;
        // the box's caps go halfway to the nearest below and above (at most margin away).
        std::vector<int> near;
        double below = 0, above = 1e300;
        bool clear = true;
        for (int k : cell.others) {
          const Point2& q = others_uv[k];
          if (q.first < u0 || q.first > u1 || q.second < v0 || q.second > v1) continue;
          near.push_back(k);
          const double r = norm(others[k]);
          if (r >= rlo && r <= rhi) clear = false;
          if (r < rlo) below = std::max(below, r);
          if (r > rhi) above = std::min(above, r);
        }
        if (clear) {
          box.r0 = std::max({rlo - margin, (below + rlo) / 2, 1e-3});
          SectorOptions so;
          so.r_near = box.r0;
          so.max_cap_edge_deg = kHandoverCapEdgeDeg;
          SectorGeometry g = sector_geometry(box.outline, so);
          box.r1 = far_radius_for(g, std::min(rhi + margin, (rhi + above) / 2));
          // The caps are flat between their points: the near one reaches in to r0 times its
          // least plane distance, the far one out to r1.
          clear = box.r0 * min_cap_plane_distance(g) > below && box.r1 < above;
        }
        if (clear) {
          h.boxes.push_back(std::move(box));
          if (h.boxes.size() > kMaxBoxes) placed = false;
          continue;
        }
        if (cell.depth >= 8) {
          placed = false;
          break;
        }
        const double um = (cell.u0 + cell.u1) / 2, vm = (cell.v0 + cell.v1) / 2;
        for (int q = 0; q < 4; ++q) {
          Cell sub{q & 1 ? um : cell.u0,
                   q & 1 ? cell.u1 : um,
                   q & 2 ? vm : cell.v0,
                   q & 2 ? cell.v1 : vm,
                   cell.depth + 1,
                   {},
                   {}};
          for (int k : cell.mine) {
            const Point2& p = mine_uv[k];
            if (p.first >= sub.u0 && p.first <= sub.u1 && p.second >= sub.v0 && p.second <= sub.v1)
              sub.mine.push_back(k);
          }
          sub.others = near;
          todo.push_back(std::move(sub));
        }
      }
      if (!placed) {
        // The part itself, grown a little, holds it when the rest of the piece lies clear:
        // by kRegionGrowth, or a third of the gap when that is narrower; less again when a
        // sharp edge's tip, which moves farther, comes within that growth of the rest.
        h.boxes.clear();
        const Bvh part_bvh = build_bvh(part);
        const Vec3 reach{1, 1, 1};
        auto gap_to = [&](const Bvh& region, double cap) {
          for (std::size_t k = 0; k < parts.size(); ++k)
            if (k != l)
              cap = std::min(cap, surface_gap(region, parts[k], lo - reach, hi + reach, cap));
          return cap;
        };
        const double gap = gap_to(part_bvh, 3 * kRegionGrowth);
        const bool clear = gap >= 3 * kMinRegionGrowth;
        std::optional<TriMesh> grown;
        for (double by = std::min(kRegionGrowth, gap / 3); clear && by >= kMinRegionGrowth;
             by /= 2) {
          grown = grown_part(part, by);
          if (!grown) break;
          const Bvh region = build_bvh(*grown);
          if (gap_to(region, by) >= by &&
              std::all_of(part.vertices.begin(), part.vertices.end(),
                          [&](const Vec3& v) { return is_inside(region, v); }))
            break;
          grown.reset();
        }
        if (grown) {
          h.region_mesh = std::move(*grown);
          placed = true;
        } else {
          note(what + (clear ? " has edges too sharp to grow its surface clear of the rest of its "
                               "piece, and no box cuts it from that: it stays"
                             : fmt::format(" lies {} the rest of its piece, too close to cut it "
                                           "from that: it stays",
                                           gap < 5e-4 ? std::string("within 0.001 mm of (touching)")
                                                      : fmt::format("{:.3f} mm from", gap))));
        }
      }
      if (placed) out.push_back(std::move(h));
    }
  }
  return out;
}

}  // namespace sherd
