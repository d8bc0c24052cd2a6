#include "sherd/search/metrics.h"

#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <thread>

#include "sherd/base/errors.h"
#include "sherd/fracture/sphere.h"
#include "sherd/fracture/spherical_polygon.h"
#include "sherd/mesh/measure.h"
#include "sherd/mesh/topology.h"
#include "sherd/puzzle/cap_triangulation.h"
#include "sherd/puzzle/chunks.h"
#include "sherd/puzzle/handover.h"
#include "sherd/puzzle/magnets.h"

namespace sherd {
namespace {

constexpr double kQuarter = std::numbers::pi / 4;

Vec3 axis(int k) { return k == 0 ? Vec3{1, 0, 0} : k == 1 ? Vec3{0, 1, 0} : Vec3{0, 0, 1}; }
double comp(const Vec3& v, int k) { return k == 0 ? v.x : k == 1 ? v.y : v.z; }

// Direction of cube-map square (f, i, j) of an n x n face; i, j may lie off the face.
Vec3 cube_dir(int f, double i, double j, int n) {
  int a = f / 2;
  double s = f % 2 ? -1 : 1;
  double u = std::tan((i / n * 2 - 1) * kQuarter), v = std::tan((j / n * 2 - 1) * kQuarter);
  return normalized(axis(a) * s + axis((a + 1) % 3) * u + axis((a + 2) % 3) * v);
}

int cube_cell(const Vec3& d, int n) {
  double ax = std::abs(d.x), ay = std::abs(d.y), az = std::abs(d.z);
  int a = ax >= ay && ax >= az ? 0 : ay >= az ? 1 : 2;
  double m = comp(d, a);
  int f = 2 * a + (m < 0 ? 1 : 0);
  double u = comp(d, (a + 1) % 3) / std::abs(m), v = comp(d, (a + 2) % 3) / std::abs(m);
  auto idx = [n](double w) {
    return std::clamp(static_cast<int>(std::floor((std::atan(w) / kQuarter + 1) / 2 * n)), 0,
                      n - 1);
  };
  return (f * n + idx(v)) * n + idx(u);
}

}  // namespace

int ShellGrid::cell_of(const Vec3& d) const { return cube_cell(d, n); }

ShellGrid make_shell_grid(const TriMesh& shell, const Bvh& bvh, int n, double facing_cosine,
                          int threads) {
  if (n < 4 || n > 1024)
    throw ConfigError(fmt::format("search.grid = {} is out of range: use 4 to 1024", n));
  ShellGrid g;
  g.n = n;
  const int cells = 6 * n * n;
  g.cell_angle = std::sqrt(4 * std::numbers::pi / cells);
  g.dir.resize(cells);
  g.neighbours.resize(cells);
  for (int f = 0; f < 6; ++f)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        int c = (f * n + j) * n + i;
        g.dir[c] = cube_dir(f, i + 0.5, j + 0.5, n);
        g.neighbours[c] = {cube_cell(cube_dir(f, i + 1.5, j + 0.5, n), n),
                           cube_cell(cube_dir(f, i - 0.5, j + 0.5, n), n),
                           cube_cell(cube_dir(f, i + 0.5, j + 1.5, n), n),
                           cube_cell(cube_dir(f, i + 0.5, j - 0.5, n), n)};
      }
  const bool inside = is_inside(bvh, Vec3{});
  std::vector<std::vector<std::pair<double, double>>> per_cell(cells);
  std::atomic<int> next{0};
  auto cast = [&] {
    for (int c = next++; c < cells; c = next++) {
      std::vector<double> h = ray_hits(bvh, Vec3{}, g.dir[c]), t;
      for (double x : h)
        if (t.empty() || x - t.back() > 1e-7 * (1 + x)) t.push_back(x);
      if (inside) t.insert(t.begin(), 0.0);
      for (std::size_t k = 0; k + 1 < t.size(); k += 2) per_cell[c].push_back({t[k], t[k + 1]});
    }
  };
  std::vector<std::thread> pool;
  for (int i = 1; i < threads; ++i) pool.emplace_back(cast);
  cast();
  for (auto& t : pool) t.join();
  g.first.assign(cells + 1, 0);
  for (int c = 0; c < cells; ++c) {
    g.first[c] = static_cast<int>(g.intervals.size());
    g.intervals.insert(g.intervals.end(), per_cell[c].begin(), per_cell[c].end());
  }
  g.first[cells] = static_cast<int>(g.intervals.size());
  g.outer_area.assign(cells, 0);
  g.inner_area.assign(cells, 0);
  g.outer_moment.assign(cells, Vec3{});
  for (const auto& tri : shell.triangles) {
    const Vec3 &a = shell.vertices[tri[0]], &b = shell.vertices[tri[1]],
               &c = shell.vertices[tri[2]];
    Vec3 nrm = cross(b - a, c - a), centroid = (a + b + c) / 3;
    double area = norm(nrm) / 2, r = norm(centroid);
    if (area <= 0 || r <= 0) continue;
    double cosine = dot(nrm, centroid) / (2 * area * r);
    int cell = g.cell_of(centroid);
    if (cosine > facing_cosine) {
      g.outer_area[cell] += area;
      g.outer_moment[cell] += centroid * area;
    } else if (cosine < -facing_cosine) {
      g.inner_area[cell] += area;
    }
  }
  return g;
}

PatternLocator::PatternLocator(const Pattern& pattern, double max_edge_deg, double inflate) {
  for (std::size_t f = 0; f < pattern.fragments.size(); ++f) {
    const auto& outline = pattern.fragments[f].outline;
    CapTriangulation cap = triangulate_spherical_polygon(outline);
    refine_cap(cap, static_cast<int>(outline.size()), max_edge_deg * std::numbers::pi / 180);
    for (const auto& t : cap.triangles) {
      Tri tri;
      for (int k = 0; k < 3; ++k) tri.v[k] = cap.directions[t[k]];
      for (int k = 0; k < 3; ++k) tri.n[k] = normalized(cross(tri.v[k], tri.v[(k + 1) % 3]));
      tri.centre = normalized(tri.v[0] + tri.v[1] + tri.v[2]);
      tri.cos_radius = std::min(
          {dot(tri.centre, tri.v[0]), dot(tri.centre, tri.v[1]), dot(tri.centre, tri.v[2])});
      tri.fragment = static_cast<int>(f);
      tris_.push_back(tri);
    }
  }
  // Buckets: squares of a coarse cube map, each listing the triangles whose
  // bounding cap comes within `inflate` of the square's bounding cap; found
  // by a flood from the square of the triangle's centre.
  const int nb = 6 * m_ * m_;
  buckets_.resize(nb);
  std::vector<Vec3>& centre = bucket_centre_;
  centre.resize(nb);
  bucket_cos_.resize(nb);
  std::vector<double> cos_r(nb), sin_r(nb);
  std::vector<std::array<int, 4>>& adjacent = adjacent_;
  adjacent.resize(nb);
  const double ci = std::cos(inflate), si = std::sin(inflate);
  for (int f = 0; f < 6; ++f)
    for (int j = 0; j < m_; ++j)
      for (int i = 0; i < m_; ++i) {
        int b = (f * m_ + j) * m_ + i;
        Vec3 c = cube_dir(f, i + 0.5, j + 0.5, m_);
        double cb =
            std::min({dot(c, cube_dir(f, i, j, m_)), dot(c, cube_dir(f, i + 1, j, m_)),
                      dot(c, cube_dir(f, i, j + 1, m_)), dot(c, cube_dir(f, i + 1, j + 1, m_))});
        cb = std::max(-1.0, cb - 1e-9);
        double sb = std::sqrt(std::max(0.0, 1 - cb * cb));
        centre[b] = c;
        bucket_cos_[b] = cb;
        cos_r[b] = cb * ci - sb * si;  // cos(rb + inflate)
        sin_r[b] = std::sqrt(std::max(0.0, 1 - cos_r[b] * cos_r[b]));
        adjacent[b] = {cube_cell(cube_dir(f, i + 1.5, j + 0.5, m_), m_),
                       cube_cell(cube_dir(f, i - 0.5, j + 0.5, m_), m_),
                       cube_cell(cube_dir(f, i + 0.5, j + 1.5, m_), m_),
                       cube_cell(cube_dir(f, i + 0.5, j - 0.5, m_), m_)};
      }
  std::vector<int> mark(nb, -1), queue;
  for (int t = 0; t < static_cast<int>(tris_.size()); ++t) {
    const Tri& tri = tris_[t];
    double ct = tri.cos_radius, st = std::sqrt(std::max(0.0, 1 - ct * ct));
    auto touches = [&](int b) {
      return dot(centre[b], tri.centre) >= cos_r[b] * ct - sin_r[b] * st - 1e-9;
    };
    queue.assign(1, bucket_of(tri.centre));
    mark[queue[0]] = t;
    for (std::size_t h = 0; h < queue.size(); ++h) {
      int b = queue[h];
      if (!touches(b) && h > 0) continue;
      buckets_[b].push_back(t);
      for (int a : adjacent[b])
        if (mark[a] != t) mark[a] = t, queue.push_back(a);
    }
  }
}

int PatternLocator::bucket_of(const Vec3& d) const { return cube_cell(d, m_); }

const std::vector<int>& PatternLocator::near(const Vec3& d) const { return buckets_[bucket_of(d)]; }

void PatternLocator::near(const Vec3& d, double cos_radius, std::vector<int>* out) const {
  // A triangle touching the cap shares a point with it, and the bucket holding that point
  // lists the triangle: the buckets whose own caps touch this one (a flood from d's) hold them
  // all. Only those whose bounding caps touch the cap are kept, each once.
  out->clear();
  const double sr = std::sqrt(std::max(0.0, 1 - cos_radius * cos_radius));
  const int nb = static_cast<int>(buckets_.size());
  std::vector<char> seen(static_cast<std::size_t>(nb), 0), taken(tris_.size(), 0);
  std::vector<int> queue{bucket_of(d)};
  seen[static_cast<std::size_t>(queue[0])] = 1;
  for (std::size_t h = 0; h < queue.size(); ++h) {
    const int b = queue[h];
    const double cb = bucket_cos_[b], sb = std::sqrt(std::max(0.0, 1 - cb * cb));
    if (h > 0 && dot(bucket_centre_[b], d) < cb * cos_radius - sb * sr - 1e-9) continue;
    for (int t : buckets_[b]) {
      if (taken[static_cast<std::size_t>(t)]) continue;
      taken[static_cast<std::size_t>(t)] = 1;
      const Tri& tri = tris_[static_cast<std::size_t>(t)];
      const double ct = tri.cos_radius, st = std::sqrt(std::max(0.0, 1 - ct * ct));
      if (dot(d, tri.centre) >= cos_radius * ct - sr * st - 1e-9) out->push_back(t);
    }
    for (int a : adjacent_[b])
      if (!seen[static_cast<std::size_t>(a)])
        seen[static_cast<std::size_t>(a)] = 1, queue.push_back(a);
  }
  std::sort(out->begin(), out->end());
}

int PatternLocator::locate(const Vec3& d) const { return locate(d, nullptr); }

int PatternLocator::locate(const Vec3& d, int* hint) const {
  if (hint && *hint >= 0) {
    const Tri& tri = tris_[*hint];
    if (dot(tri.n[0], d) >= 0 && dot(tri.n[1], d) >= 0 && dot(tri.n[2], d) >= 0)
      return tri.fragment;
  }
  double best = -1e300;
  int fragment = 0;
  auto test = [&](int t) {
    const Tri& tri = tris_[t];
    double m = std::min({dot(tri.n[0], d), dot(tri.n[1], d), dot(tri.n[2], d)});
    if (m > best) best = m, fragment = tri.fragment;
    return m >= 0;
  };
  auto found = [&](int t) {
    if (hint) *hint = t;
    return tris_[t].fragment;
  };
  for (int t : near(d))
    if (test(t)) return found(t);
  if (best < -0.05)  // not even close: search everything
    for (int t = 0; t < static_cast<int>(tris_.size()); ++t)
      if (test(t)) return found(t);
  if (hint) *hint = -1;
  return fragment;
}

HullExtent hull_extent(std::vector<std::pair<double, double>> p) {
  // Near-duplicates (clip points a rounding error apart) would make hull edges
  // of random direction that mislead the calipers: snap to a 1e-6 grid first.
  for (auto& q : p) q = {std::round(q.first * 1e6) / 1e6, std::round(q.second * 1e6) / 1e6};
  std::sort(p.begin(), p.end());
  p.erase(std::unique(p.begin(), p.end()), p.end());
  if (p.size() < 2) return {};
  auto cr = [](const auto& o, const auto& a, const auto& b) {
    return (a.first - o.first) * (b.second - o.second) -
           (a.second - o.second) * (b.first - o.first);
  };
  std::vector<std::pair<double, double>> h(2 * p.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {  // Andrew's monotone chain
    while (k >= 2 && cr(h[k - 2], h[k - 1], p[i]) <= 0) --k;
    h[k++] = p[i];
  }
  for (std::size_t i = p.size() - 1, t = k + 1; i-- > 0;) {
    while (k >= t && cr(h[k - 2], h[k - 1], p[i]) <= 0) --k;
    h[k++] = p[i];
  }
  h.resize(k - 1);
  HullExtent out;
  for (std::size_t i = 0; i < h.size(); ++i)  // hulls hold hundreds of points: all pairs
    for (std::size_t j = i + 1; j < h.size(); ++j)
      out.length =
          std::max(out.length, std::hypot(h[j].first - h[i].first, h[j].second - h[i].second));
  if (h.size() < 3) return out;
  // Rotating calipers: the width is attained with one side on a hull edge.
  double best = 1e300;
  std::size_t far = 1, m = h.size();
  for (std::size_t i = 0; i < m; ++i) {
    const auto &a = h[i], &b = h[(i + 1) % m];
    double len = std::hypot(b.first - a.first, b.second - a.second);
    if (len == 0) continue;
    while (cr(a, b, h[(far + 1) % m]) > cr(a, b, h[far])) far = (far + 1) % m;
    best = std::min(best, cr(a, b, h[far]) / len);
  }
  out.width = best;
  return out;
}

double min_width(std::vector<std::pair<double, double>> p) {
  return hull_extent(std::move(p)).width;
}

bool is_convex_outline(const std::vector<Vec3>& outline) {
  const std::size_t n = outline.size();
  if (n < 3) return false;
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3 &a = outline[(i + n - 1) % n], &b = outline[i], &c = outline[(i + 1) % n];
    // Counter-clockwise outlines turn left at every corner; a tolerance for the
    // near-collinear corners of merged Voronoi vertices.
    if (dot(cross(b - a, c - b), b) < -1e-12) return false;
  }
  return true;
}

Vec3 euler_degrees(const Mat3& q) {
  const double k = 180 / std::numbers::pi;
  double sy = std::clamp(-q.m[2][0], -1.0, 1.0);
  double y = std::asin(sy), x, z;
  if (std::abs(sy) < 1 - 1e-12) {
    x = std::atan2(q.m[2][1], q.m[2][2]);
    z = std::atan2(q.m[1][0], q.m[0][0]);
  } else {  // gimbal lock: put everything in z
    x = 0;
    z = std::atan2(-q.m[0][1], q.m[1][1]);
  }
  return {x * k, y * k, z * k};
}

namespace {

// Width and length of points (3D) projected on the plane perpendicular to unit c.
HullExtent projected_extent(const std::vector<Vec3>& pts, const Vec3& c) {
  const auto [e1, e2] = disc_frame(c);
  std::vector<std::pair<double, double>> p;
  p.reserve(pts.size());
  for (const auto& v : pts) p.push_back({dot(v, e1), dot(v, e2)});
  return hull_extent(std::move(p));
}

void add_polygon(const std::vector<Vec3>& poly, double fc, PieceMetrics& m, Vec3& moment,
                 std::vector<Vec3>& pts) {
  Vec3 nrm{}, centroid{};
  for (std::size_t i = 1; i + 1 < poly.size(); ++i) {
    Vec3 n = cross(poly[i] - poly[0], poly[i + 1] - poly[0]);
    nrm += n;
    centroid += (poly[0] + poly[i] + poly[i + 1]) * (norm(n) / 3);
  }
  double twice = norm(nrm);
  if (twice <= 0) return;
  centroid = centroid / twice;
  double r = norm(centroid), cosine = r > 0 ? dot(nrm, centroid) / (twice * r) : 0;
  if (cosine > fc) {
    m.outer_area += twice / 2;
    moment += centroid * (twice / 2);
  } else if (cosine < -fc) {
    m.inner_area += twice / 2;
  }
  pts.insert(pts.end(), poly.begin(), poly.end());
}

// Sutherland-Hodgman: keeps the part of poly with dot(n, x) >= 0.
std::vector<Vec3> clip(const std::vector<Vec3>& poly, const Vec3& n) {
  std::vector<Vec3> out;
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const Vec3 &a = poly[i], &b = poly[(i + 1) % poly.size()];
    double da = dot(n, a), db = dot(n, b);
    if (da >= 0) out.push_back(a);
    if ((da >= 0) != (db >= 0)) out.push_back(a + (b - a) * (da / (da - db)));
  }
  return out;
}

}  // namespace

double pull_off_share(const std::vector<Vec3>& points, const Bvh& core, double max_angle_deg,
                      double enough) {
  if (points.empty()) return 0;
  Vec3 c{0, 0, 0};
  for (const Vec3& p : points) c += p;
  const Vec3 u = norm(c) > 0 ? normalized(c) : Vec3{0, 0, 1};
  const std::size_t step = std::max<std::size_t>(1, points.size() / 1500);
  const std::size_t samples = (points.size() + step - 1) / step;
  const double nowhere = std::numeric_limits<double>::infinity();
  const double max_angle = max_angle_deg * std::numbers::pi / 180;
  // A point is held when its ray passes through the core for kPullOffChord or
  // more; one that only touches it (a crease of the core within the clearance,
  // where the ray meets the surface and leaves at once) slides past.
  auto held = [&](const Vec3& from, const Vec3& w) {
    if (first_hit(core, from, w) == nowhere) return false;
    std::vector<double> t = ray_hits(core, from, w);
    t.erase(std::unique(t.begin(), t.end(), [](double a, double b) { return b - a < 1e-7; }),
            t.end());
    for (std::size_t i = 0; i + 1 < t.size(); i += 2)
      if (t[i + 1] - t[i] >= kPullOffChord) return true;
    return false;
  };
  double least = 1;
  // The share held in direction w; once it cannot beat `least`, counting stops (at a
  // share no less than least), which changes no result and spares most rays of a piece
  // that locks (every direction holds it).
  auto share = [&](const Vec3& w) {
    std::size_t hits = 0;
    const double n = static_cast<double>(samples);
    for (std::size_t k = 0; k < points.size(); k += step)
      if (held(points[k] + w * 0.05, w) && static_cast<double>(++hits) / n >= least) break;
    return static_cast<double>(hits) / n;
  };
  // Direction at angle th from `axis`, turned by ph about it.
  auto turned = [](const Vec3& axis, double th, double ph) {
    const auto [e1, e2] = disc_frame(axis);
    return normalized(axis * std::cos(th) + (e1 * std::cos(ph) + e2 * std::sin(ph)) * std::sin(th));
  };
  Vec3 best = u;
  // The centroid's direction first, then rings of 12 every 10 degrees.
  const int rings = std::max(0, static_cast<int>(std::floor(max_angle_deg / 10 + 1e-9)));
  for (int a = 0; a <= rings && least >= enough; ++a)
    for (int b = 0; b < (a ? 12 : 1) && least >= enough; ++b) {
      const Vec3 w = turned(u, a * 10 * std::numbers::pi / 180, b * 2 * std::numbers::pi / 12);
      if (const double s = share(w); s < least) least = s, best = w;
    }
  // A piece held over and under a bulge of the core (an urn's belly) comes off
  // only in a narrow band of directions, which the 10-degree grid may step
  // over: walk from the best one in ever smaller steps.
  for (double h = 5 * std::numbers::pi / 180;
       least >= enough && h > 0.2 * std::numbers::pi / 180;) {
    bool moved = false;
    for (int b = 0; b < 8 && least >= enough; ++b) {
      const Vec3 w = turned(best, h, b * 2 * std::numbers::pi / 8);
      if (std::acos(std::clamp(dot(w, u), -1.0, 1.0)) > max_angle + 1e-9) continue;
      if (const double s = share(w); s < least) least = s, best = w, moved = true;
    }
    if (!moved) h /= 2;
  }
  return least;
}

std::optional<TriMesh> exact_cut(const TriMesh& shell, const std::vector<Vec3>& outline) {
  if (outline.size() < 3 || !is_convex_outline(outline)) return std::nullopt;
  // A convex outline's cone is the intersection of the half-spaces of its walls.
  std::vector<HalfSpace> walls;
  for (std::size_t k = 0; k < outline.size(); ++k) {
    const Vec3 n = cross(outline[k], outline[(k + 1) % outline.size()]);
    if (norm(n) <= 0) return std::nullopt;
    // Corners on one great circle (a hemisphere's) share a wall: cut it once.
    if (walls.empty() || dot(walls.back().normal, normalized(n)) < 1 - 1e-12)
      walls.push_back({normalized(n), 0});
  }
  try {
    return cut_chunk(shell, walls);
  } catch (const GeometryError&) {
    return std::nullopt;  // an open shell: the grid's count stands
  }
}

namespace {

// The volumes of a cut's solid parts, largest first (a surface of negative volume is a
// cavity's, inside one of them).
std::vector<double> part_volumes(const TriMesh& cut) {
  std::vector<double> volumes;
  for (const TriMesh& part : split_components(cut))
    if (const double v = signed_volume(part); v > 0) volumes.push_back(v);
  std::sort(volumes.begin(), volumes.end(), std::greater<>());
  return volumes;
}

// (components, crumbs) of parts of these volumes, by the definitions in metrics.h.
std::pair<int, int> count_parts(const std::vector<double>& volumes, const MetricOptions& opt) {
  double total = 0;
  for (double v : volumes) total += v;
  int components = 0, crumbs = 0;
  for (double v : volumes)
    if (v >= opt.min_component_share * total)
      ++components;
    else if (v >= opt.min_chip_volume)
      ++crumbs;
  return {components, crumbs};
}

}  // namespace

std::optional<std::pair<int, int>> exact_parts(const TriMesh& shell,
                                               const std::vector<Vec3>& outline,
                                               const MetricOptions& opt) {
  const std::optional<TriMesh> cut = exact_cut(shell, outline);
  if (!cut) return std::nullopt;
  const std::vector<double> volumes = part_volumes(*cut);
  if (volumes.empty()) return std::pair{0, 0};
  if (opt.adopt_loose) return std::pair{1, 0};  // render hands the rest to the neighbours
  return count_parts(volumes, opt);
}

namespace {

// With adopt_loose: a loose part counts (as one more component) when render would not hand it
// to a neighbour (find_handovers on the cut pieces: it touches no neighbour's main body, or no
// box or grown region cuts it from the rest of its piece). Needs every piece's cut.
std::vector<Handover> adopted_parts(const Pattern& pattern,
                                    const std::vector<std::optional<TriMesh>>& cuts,
                                    const std::vector<std::vector<double>>& volumes,
                                    const MetricOptions& opt, PuzzleMetrics& out) {
  const std::size_t nf = pattern.fragments.size();
  std::vector<int> loose(nf, 0);
  bool any = false;
  for (std::size_t f = 0; f < nf; ++f) {
    if (out.pieces[f].empty) continue;
    if (!cuts[f]) return {};  // a ragged fragment: no neighbours to judge by
    for (std::size_t k = 1; k < volumes[f].size(); ++k)
      loose[f] += volumes[f][k] >= opt.min_chip_volume;
    any = any || loose[f] > 0;
  }
  if (!any) return {};
  std::vector<std::vector<Vec3>> outlines;
  std::vector<TriMesh> pieces;
  for (std::size_t f = 0; f < nf; ++f) {
    outlines.push_back(pattern.fragments[f].outline);
    pieces.push_back(cuts[f] ? *cuts[f] : TriMesh{});
  }
  std::vector<char> gives(nf, 0);
  std::vector<Handover> handovers = find_handovers(outlines, pieces, opt.min_chip_volume);
  for (const Handover& h : handovers) {
    --loose[static_cast<std::size_t>(h.from)];
    gives[static_cast<std::size_t>(h.from)] = 1;
  }
  for (std::size_t f = 0; f < nf; ++f) {
    PieceMetrics& p = out.pieces[f];
    if (p.empty) continue;
    if (loose[f] > 0) p.components = 1 + loose[f];
    if (!gives[f]) continue;
    // A piece that gives parts away is printed as its main body: its size is that body's
    // (camel: a piece of 9 gave two slices of a leg and kept 40 mm across).
    std::vector<TriMesh> parts = split_components(pieces[f]);
    const auto main = std::max_element(
        parts.begin(), parts.end(),
        [](const auto& a, const auto& b) { return signed_volume(a) < signed_volume(b); });
    if (main == parts.end()) continue;
    const PieceMetrics body = measure_piece_stl(*main, pattern.fragments[f], opt);
    p.size_across = body.size_across;
    p.length = body.length;
    p.centre = body.centre;
  }
  return handovers;
}

}  // namespace

PuzzleMetrics measure_metrics(const Pattern& pattern, const TriMesh& shell, const Bvh& bvh,
                              const ShellGrid& grid, const MetricOptions& opt, const Bvh* core,
                              int threads) {
  // The locator's buckets are widened by the angle the shell's triangles span seen from O, up
  // to kMostInflate: a few long triangles near O (a simplified flat face of a slim figure, 84
  // degrees on the faerie) would put every triangle of the pattern in every bucket, and each
  // check would take minutes; the wider triangles gather theirs from every bucket they touch.
  constexpr double kMostInflate = 0.2;  // radians
  double inflate = 0;
  for (const auto& t : shell.triangles) {
    Vec3 c = shell.vertices[t[0]] + shell.vertices[t[1]] + shell.vertices[t[2]];
    if (norm(c) == 0) continue;
    c = normalized(c);
    for (int k = 0; k < 3; ++k)
      if (norm(shell.vertices[t[k]]) > 0)
        inflate = std::max(
            inflate, std::acos(std::clamp(dot(c, normalized(shell.vertices[t[k]])), -1.0, 1.0)));
  }
  const double widened = std::min(inflate, kMostInflate);
  PatternLocator loc(pattern, opt.locator_edge_deg, widened + 1e-6);
  std::vector<int> wide;  // the pattern's triangles near a triangle wider than `widened`
  std::vector<int> labels(grid.dir.size());
  for (std::size_t c = 0; c < grid.dir.size(); ++c) labels[c] = loc.locate(grid.dir[c]);
  PuzzleMetrics out = grid_metrics(pattern, labels, Mat3{}, grid, opt);
  const std::size_t nf = pattern.fragments.size();
  std::vector<Vec3> moment(nf);
  std::vector<std::vector<Vec3>> pts(nf);
  for (auto& p : out.pieces) p.outer_area = p.inner_area = 0;
  for (const auto& t : shell.triangles) {
    std::vector<Vec3> tri{shell.vertices[t[0]], shell.vertices[t[1]], shell.vertices[t[2]]};
    Vec3 c = tri[0] + tri[1] + tri[2];
    if (norm(c) == 0) continue;
    c = normalized(c);
    double cs = 1;
    for (const auto& v : tri)
      if (norm(v) > 0) cs = std::min(cs, dot(c, normalized(v)));
    double ss = std::sqrt(std::max(0.0, 1 - cs * cs));
    const bool narrow = cs >= std::cos(widened);
    if (!narrow) loc.near(c, cs, &wide);
    for (int ti : narrow ? loc.near(c) : wide) {
      const auto& st = loc.triangles()[ti];
      double ct = st.cos_radius, sn = std::sqrt(std::max(0.0, 1 - ct * ct));
      if (dot(c, st.centre) < cs * ct - ss * sn - 1e-9) continue;
      std::vector<Vec3> poly = tri;
      for (int k = 0; k < 3 && poly.size() >= 3; ++k) poly = clip(poly, st.n[k]);
      if (poly.size() >= 3)
        add_polygon(poly, opt.facing_cosine, out.pieces[st.fragment], moment[st.fragment],
                    pts[st.fragment]);
    }
  }
  for (std::size_t f = 0; f < nf; ++f) {
    PieceMetrics& p = out.pieces[f];
    p.centre = norm(moment[f]) > 0 ? normalized(moment[f]) : pattern.fragments[f].site;
    const HullExtent e = projected_extent(pts[f], p.centre);
    p.size_across = e.width;
    p.length = e.length;
    p.empty = pts[f].empty();
  }
  if (opt.bed) {
    // The piece's hull is that of its shell surface inside the cone (the walls' faces end on
    // it): the bed test of sherd print on it, first, since a piece too large for the bed
    // rejects the pattern whatever else it measures (a slim figure's piece from O to its feet).
    std::atomic<std::size_t> next{0};
    auto fit = [&] {
      for (std::size_t f = next++; f < nf; f = next++)
        if (!out.pieces[f].empty)
          out.pieces[f].bed_fit =
              best_bed_fit(pts[f], radial_directions(pts[f]), *opt.bed, opt.bed_margin);
    };
    std::vector<std::thread> pool;
    for (int t = 1; t < std::max(1, threads); ++t) pool.emplace_back(fit);
    fit();
    for (auto& th : pool) th.join();
    for (const auto& p : out.pieces)
      out.too_large = out.too_large || (p.bed_fit && p.bed_fit->misfit > 1);
    if (out.too_large) {
      judge(out, opt);
      return out;
    }
  }
  std::vector<Handover> handovers;  // with adopt_loose: the loose parts render would hand over
  if (opt.require_one_component) {
    // The grid joins parts whose rays' intervals lie within a cell of each other (a tail
    // hanging 3 mm behind the rump); the piece's solid, cut from the shell by its walls,
    // says how many parts render makes.
    std::vector<std::optional<TriMesh>> cuts(nf);
    std::vector<std::vector<double>> volumes(nf);
    std::atomic<std::size_t> next{0};
    auto count = [&] {
      for (std::size_t f = next++; f < nf; f = next++) {
        if (out.pieces[f].empty) continue;
        cuts[f] = exact_cut(shell, pattern.fragments[f].outline);
        if (!cuts[f]) continue;
        volumes[f] = part_volumes(*cuts[f]);
        if (!opt.adopt_loose)
          std::tie(out.pieces[f].components, out.pieces[f].crumbs) = count_parts(volumes[f], opt);
      }
    };
    std::vector<std::thread> pool;
    for (int t = 1; t < std::max(1, threads); ++t) pool.emplace_back(count);
    count();
    for (auto& th : pool) th.join();
    if (opt.adopt_loose) handovers = adopted_parts(pattern, cuts, volumes, opt, out);
    // A piece in parts rejects the pattern: the costly figures would change nothing.
    for (const auto& p : out.pieces)
      out.parts_only = out.parts_only || p.components > 1 || p.crumbs > 0;
    if (out.parts_only) {
      judge(out, opt);
      return out;
    }
  }
  if (opt.require_pull_off && core) {
    std::atomic<std::size_t> next{0};
    auto pull = [&] {
      for (std::size_t f = next++; f < nf; f = next++)
        if (!out.pieces[f].empty)
          out.pieces[f].pull_off_share = pull_off_share(pts[f], *core, 60, kPullOffSearchTolerance);
    };
    std::vector<std::thread> pool;
    for (int t = 1; t < std::max(1, threads); ++t) pool.emplace_back(pull);
    pull();
    for (auto& th : pool) th.join();
  }
  if (opt.require_magnets) {
    std::vector<std::optional<Bvh>> regions;
    for (const Handover& h : handovers)
      regions.push_back(h.region_mesh.triangles.empty() ? std::nullopt
                                                        : std::optional(build_bvh(h.region_mesh)));
    std::atomic<std::size_t> next{0};
    auto place = [&] {
      for (std::size_t f = next++; f < nf; f = next++) {
        PieceMetrics& p = out.pieces[f];
        if (p.empty) continue;
        MagnetPlacement mp =
            place_magnets(pattern.fragments[f].outline, bvh, core, opt.magnets, opt.kerf);
        // A magnet in a part the piece gives away leaves with it (render leaves it out).
        for (std::size_t k = 0; k < handovers.size(); ++k)
          if (handovers[k].from == static_cast<int>(f))
            std::erase_if(mp.magnets, [&](const Magnet& m) {
              return hands_over_magnet(handovers[k], m, regions[k] ? &*regions[k] : nullptr);
            });
        p.magnets_fit = std::min<int>(static_cast<int>(mp.magnets.size()), opt.magnets.k_min);
        double best = -1e300;
        for (const auto& m : mp.magnets)
          best = std::max(best, m.edge_distance - opt.magnets.edge_margin - opt.kerf / 2);
        if (!mp.magnets.empty())
          p.magnet_margin = best;
        else if (!mp.problems.empty())
          p.magnet_problem = mp.problems.front();
      }
    };
    std::vector<std::thread> pool;
    for (int i = 1; i < threads; ++i) pool.emplace_back(place);
    place();
    for (auto& t : pool) t.join();
  }
  judge(out, opt);
  return out;
}

PieceMetrics measure_piece_stl(const TriMesh& piece, const Fragment& fragment,
                               const MetricOptions& opt) {
  PieceMetrics m;
  Vec3 moment{};
  std::vector<Vec3> pts;
  for (const auto& t : piece.triangles)
    add_polygon({piece.vertices[t[0]], piece.vertices[t[1]], piece.vertices[t[2]]},
                opt.facing_cosine, m, moment, pts);
  pts = piece.vertices;
  m.centre = norm(moment) > 0 ? normalized(moment) : fragment.site;
  const HullExtent e = projected_extent(pts, m.centre);
  m.size_across = e.width;
  m.length = e.length;
  m.convex = is_convex_outline(fragment.outline);
  m.elongation = fragment_elongation(fragment.outline);
  if (!m.convex) {
    // The widest disc that fits: the largest distance of a vertex from the
    // fracture walls (a stride keeps it to about 4000 vertices).
    const std::size_t stride = std::max<std::size_t>(1, pts.size() / 4000);
    for (std::size_t i = 0; i < pts.size(); i += stride)
      m.inscribed_radius =
          std::max(m.inscribed_radius, distance_to_walls(fragment.outline, pts[i]));
  }
  m.components = static_cast<int>(split_components(piece).size());
  m.empty = piece.triangles.empty();
  finish_shape(m);
  return m;
}

void finish_shape(PieceMetrics& p) {
  p.width = p.convex ? p.size_across : std::min(p.size_across, 2 * p.inscribed_radius);
}

double fragment_elongation(const std::vector<Vec3>& outline) {
  return spherical_elongation(outline);
}

void judge(PuzzleMetrics& pm, const MetricOptions& opt) {
  pm.reasons.clear();
  const int n = static_cast<int>(pm.pieces.size());
  double sum = 0, sum2 = 0;
  int used = 0;
  pm.min_size_across = pm.min_roundness = pm.min_width = 1e300;
  pm.max_spike_fraction = pm.max_elongation = 0;
  for (int i = 0; i < n; ++i) {
    PieceMetrics& p = pm.pieces[i];
    std::string name = piece_name(i, n);
    if (p.empty) {
      if (!opt.allow_empty) pm.reasons.push_back(name + ": its sector holds no material");
      continue;
    }
    p.roundness = p.size_across > 0 ? std::min(1.0, 2 * p.inscribed_radius / p.size_across) : 0;
    finish_shape(p);
    ++used;
    sum += p.outer_area;
    sum2 += p.outer_area * p.outer_area;
    pm.min_size_across = std::min(pm.min_size_across, p.size_across);
    pm.min_width = std::min(pm.min_width, p.width);
    pm.max_elongation = std::max(pm.max_elongation, p.elongation);
    pm.min_roundness = std::min(pm.min_roundness, p.roundness);
    pm.max_spike_fraction = std::max(pm.max_spike_fraction, p.spike_fraction);
    if (p.size_across < opt.min_size_across)
      pm.reasons.push_back(
          fmt::format("{}: {:.1f} mm across, need {}", name, p.size_across, opt.min_size_across));
    else if (p.width < opt.min_size_across)
      pm.reasons.push_back(fmt::format("{}: a sliver, {:.1f} mm across its narrowest part, need {}",
                                       name, p.width, opt.min_size_across));
    if (!p.convex && p.elongation > opt.max_elongation)
      pm.reasons.push_back(
          fmt::format("{}: a sliver, {:.1f} times as long as a round piece of its area, at most {}",
                      name, p.elongation, opt.max_elongation));
    if (opt.bed && p.bed_fit && p.bed_fit->misfit > 1)
      pm.reasons.push_back(fmt::format(
          "{}: {:.0f} x {:.0f} x {:.0f} mm lying its best way, larger than print.bed {:g} x {:g} x "
          "{:g} mm",
          name, p.bed_fit->width, p.bed_fit->depth, p.bed_fit->height, opt.bed->x, opt.bed->y,
          opt.bed->z));
    if (opt.require_pull_off && p.pull_off_share >= kPullOffSearchTolerance)
      pm.reasons.push_back(fmt::format("{}: cannot be pulled off the core ({:.0f} % runs into it)",
                                       name, 100 * p.pull_off_share));
    if (opt.require_one_component && p.components > 1)
      pm.reasons.push_back(fmt::format("{}: {} separate parts", name, p.components));
    else if (opt.require_one_component && p.crumbs > 0)  // verify rejects a loose chip of any size
      pm.reasons.push_back(
          fmt::format("{}: {} loose chip{}", name, p.crumbs, p.crumbs > 1 ? "s" : ""));
    // The shortfall when a hole came near, else why none fits at all (a thin wall, no core
    // under it), never "0.0 mm short".
    if (opt.require_magnets && p.magnets_fit < opt.magnets.k_min)
      pm.reasons.push_back(
          fmt::format("{}: room for {} of {} magnets{}", name, p.magnets_fit, opt.magnets.k_min,
                      p.magnet_margin < 0
                          ? fmt::format(" ({:.1f} mm short of the edge margin)", -p.magnet_margin)
                      : !p.magnet_problem.empty() ? fmt::format(" ({})", p.magnet_problem)
                                                  : std::string()));
  }
  if (used == 0) {
    pm.min_size_across = pm.min_roundness = pm.min_width = 0;
    pm.reasons.push_back("no piece holds material");
  }
  double mean = used ? sum / used : 0;
  pm.outer_area = sum;
  pm.area_cv = mean > 0 ? std::sqrt(std::max(0.0, sum2 / used - mean * mean)) / mean : 0;
  pm.pass = pm.reasons.empty();
  double margin = std::clamp(
      (pm.min_size_across - opt.min_size_across) / std::max(opt.min_size_across, 1e-9), 0.0, 1.0);
  pm.score = opt.w_size * margin + opt.w_balance * (1 - std::min(pm.area_cv, 1.0)) +
             opt.w_round * pm.min_roundness +
             opt.w_spike * (1 - std::min(pm.max_spike_fraction, 1.0));
}

nlohmann::json to_json(const PieceMetrics& m) {
  return {{"empty", m.empty},
          {"outer_area_mm2", m.outer_area},
          {"inner_area_mm2", m.inner_area},
          {"size_across_mm", m.size_across},
          {"width_mm", m.width},
          {"length_mm", m.length},
          {"elongation", m.elongation},
          {"convex", m.convex},
          {"centre", {m.centre.x, m.centre.y, m.centre.z}},
          {"components", m.components},
          {"crumbs", m.crumbs},
          {"pull_off_share", m.pull_off_share},
          {"magnets_fit", m.magnets_fit},
          {"magnet_margin_mm", m.magnet_margin},
          {"inscribed_radius_mm", m.inscribed_radius},
          {"roundness", m.roundness},
          {"spike_fraction", m.spike_fraction}};
}

nlohmann::json to_json(const PuzzleMetrics& m) {
  nlohmann::json pieces = nlohmann::json::array();
  for (const auto& p : m.pieces) pieces.push_back(to_json(p));
  return {{"pass", m.pass},
          {"reasons", m.reasons},
          {"score", m.score},
          {"area_cv", m.area_cv},
          {"min_size_across_mm", m.min_size_across},
          {"min_width_mm", m.min_width},
          {"max_elongation", m.max_elongation},
          {"min_roundness", m.min_roundness},
          {"max_spike_fraction", m.max_spike_fraction},
          {"outer_area_mm2", m.outer_area},
          {"pieces", pieces}};
}

}  // namespace sherd
