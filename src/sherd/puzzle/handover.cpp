#include "sherd/puzzle/handover.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <utility>

#include "sherd/mesh/measure.h"
#include "sherd/mesh/topology.h"
#include "sherd/puzzle/sector.h"

namespace sherd {
namespace {

using Point2 = std::pair<double, double>;

double turn(const Point2& o, const Point2& a, const Point2& b) {
  return (a.first - o.first) * (b.second - o.second) - (a.second - o.second) * (b.first - o.first);
}

// Counter-clockwise convex hull (Andrew's monotone chain), no collinear points.
std::vector<Point2> convex_hull(std::vector<Point2> p) {
  std::sort(p.begin(), p.end());
  p.erase(std::unique(p.begin(), p.end()), p.end());
  if (p.size() < 3) return p;
  std::vector<Point2> h(2 * p.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && turn(h[k - 2], h[k - 1], p[i]) <= 0) --k;
    h[k++] = p[i];
  }
  for (std::size_t i = p.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && turn(h[k - 2], h[k - 1], p[i - 1]) <= 0) --k;
    h[k++] = p[i - 1];
  }
  h.resize(k - 1);
  return h;
}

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

// Sample points of a mesh for the box test: vertices, edge midpoints, centroids.
std::vector<Vec3> samples(const TriMesh& m) {
  std::vector<Vec3> out(m.vertices);
  for (const auto& t : m.triangles) {
    const Vec3 &a = m.vertices[t[0]], &b = m.vertices[t[1]], &c = m.vertices[t[2]];
    out.push_back((a + b + c) / 3);
    out.push_back((a + b) / 2);
    out.push_back((b + c) / 2);
    out.push_back((c + a) / 2);
  }
  return out;
}

}  // namespace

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

std::vector<Handover> find_handovers(const std::vector<std::vector<Vec3>>& outlines,
                                     const std::vector<TriMesh>& pieces, double min_volume,
                                     std::vector<std::string>* notes,
                                     const std::vector<bool>& may_give) {
  std::vector<Handover> out;
  auto note = [&](std::string line) {
    if (notes) notes->push_back(std::move(line));
  };
  const int count = static_cast<int>(std::min(outlines.size(), pieces.size()));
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
          if (j >= 0 && j < count && !pieces[j].triangles.empty())
            contact[j] += triangle_area(part, t);
        }
      }
      if (contact.empty()) {
        note(what + " touches no neighbouring piece: it stays");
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
      const Vec3 e1 =
          normalized(std::abs(c.x) < 0.9 ? cross(c, Vec3{1, 0, 0}) : cross(c, Vec3{0, 1, 0}));
      const Vec3 e2 = cross(c, e1);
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
      std::vector<Vec3> others;
      for (std::size_t k = 0; k < parts.size(); ++k)
        if (k != l) {
          std::vector<Vec3> s = samples(parts[k]);
          others.insert(others.end(), s.begin(), s.end());
        }
      // One box around the whole part, else boxes around the cells of an n x n x n grid
      // over its directions (gnomonic, around c) and radii, each clear of the rest of the
      // piece: a part that curls round some of the main body, or runs close beside it.
      std::vector<Point2> flat;
      for (const Vec3& v : part.vertices)
        flat.push_back({dot(v, e1) / dot(v, c), dot(v, e2) / dot(v, c)});
      struct Bounds {
        double lo[3], hi[3];
      };
      std::vector<Bounds> tri_bounds;  // per triangle: u, v and radius ranges of its corners
      Bounds all{{1e300, 1e300, 1e300}, {-1e300, -1e300, -1e300}};
      for (const auto& t : part.triangles) {
        Bounds b{{1e300, 1e300, 1e300}, {-1e300, -1e300, -1e300}};
        for (auto v : t) {
          const double x[3] = {flat[v].first, flat[v].second, norm(part.vertices[v])};
          for (int k = 0; k < 3; ++k) {
            b.lo[k] = std::min(b.lo[k], x[k]);
            b.hi[k] = std::max(b.hi[k], x[k]);
            all.lo[k] = std::min(all.lo[k], x[k]);
            all.hi[k] = std::max(all.hi[k], x[k]);
          }
        }
        tri_bounds.push_back(b);
      }
      bool placed = false;
      for (int n : {1, 2, 3, 4}) {
        for (double margin : {1.0, 0.3}) {
          Handover h;
          h.from = i;
          h.to = to;
          h.volume = volume[l];
          bool clear = true;
          for (int cell = 0; cell < n * n * n && clear; ++cell) {
            const int idx[3] = {cell % n, (cell / n) % n, cell / (n * n)};
            double lo[3], hi[3];
            for (int k = 0; k < 3; ++k) {
              lo[k] = all.lo[k] + (all.hi[k] - all.lo[k]) * idx[k] / n;
              hi[k] = all.lo[k] + (all.hi[k] - all.lo[k]) * (idx[k] + 1) / n;
            }
            // The triangles whose corners' ranges meet the cell (so the boxes cover the part).
            std::vector<Point2> pts;
            double rlo = 1e300, rhi = 0;
            for (std::size_t t = 0; t < part.triangles.size(); ++t) {
              const Bounds& b = tri_bounds[t];
              bool meets = true;
              for (int k = 0; k < 3; ++k) meets = meets && b.hi[k] >= lo[k] && b.lo[k] <= hi[k];
              if (!meets) continue;
              for (auto v : part.triangles[t]) pts.push_back(flat[v]);
              rlo = std::min(rlo, b.lo[2]);
              rhi = std::max(rhi, b.hi[2]);
            }
            if (pts.empty()) continue;
            const std::vector<Point2> hull = convex_hull(pts);
            const double delta = margin / rlo / std::cos(M_PI / 8);
            std::vector<Point2> grown;
            for (const auto& p : hull)
              for (int q = 0; q < 8; ++q)
                grown.push_back({p.first + delta * std::cos(q * M_PI / 4),
                                 p.second + delta * std::sin(q * M_PI / 4)});
            HandoverBox box;
            for (const auto& p : convex_hull(grown))
              box.outline.push_back(normalized(c + e1 * p.first + e2 * p.second));
            if (box.outline.size() < 3) {
              clear = false;
              break;
            }
            box.r0 = std::max(rlo - margin, 1e-3);
            // The box's caps are flat between their points: the far one must clear the
            // part, and the near one reaches in to r0 times its least plane distance.
            SectorOptions so;
            so.r_near = box.r0;
            so.max_cap_edge_deg = kHandoverCapEdgeDeg;
            SectorGeometry g = sector_geometry(box.outline, so);
            box.r1 = far_radius_for(g, rhi + margin);
            const double reach = box.r0 * min_cap_plane_distance(g);
            clear = std::none_of(others.begin(), others.end(), [&](const Vec3& p) {
              const double r = norm(p);
              return r >= reach && r <= box.r1 && in_convex_cone(box.outline, p);
            });
            h.boxes.push_back(std::move(box));
          }
          if (!clear) continue;
          out.push_back(std::move(h));
          placed = true;
          break;
        }
        if (placed) break;
      }
      if (!placed) note(what + " cannot be cut from its main body by up to 64 boxes: it stays");
    }
  }
  return out;
}

}  // namespace sherd
