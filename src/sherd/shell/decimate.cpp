// Edge collapses for closed level-set surfaces, within a distance bound.
//
// meshoptimizer's simplifier left folds and needle triangles on OpenVDB's
// level sets (their vertices sit on the voxel lattice, many on one line), so
// this one checks what it needs for itself, collapse by collapse:
// - topology: the link condition (the two ends of an edge share exactly the
//   two neighbours across it), so a closed manifold stays one;
// - shape: no triangle turns by more than about 70 degrees, none faces away
//   from the surface normals of its corners, none becomes a needle;
// - distance: the input's vertices and its triangles' centroids stay within
//   the bound of the triangles that cover them, and face about the same way
//   (a triangle across a crease covers neither side).
// Vertices never move (half-edge collapses), so the result's vertices lie on
// the level set; collapses go in rising order of their quadric error
// (Garland-Heckbert), in sweeps at rising thresholds.
#include "sherd/shell/decimate.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <future>
#include <limits>
#include <optional>
#include <vector>

#include "sherd/mesh/measure.h"
#include "sherd/mesh/raycast.h"
#include "sherd/mesh/topology.h"

namespace sherd {
namespace {

// Symmetric 4x4 quadric of squared distances to planes: 10 coefficients.
struct Quadric {
  std::array<double, 10> a{};
  void add_plane(const Vec3& n, double d, double w) {
    const double p[4] = {n.x, n.y, n.z, d};
    int k = 0;
    for (int i = 0; i < 4; ++i)
      for (int j = i; j < 4; ++j) a[k++] += w * p[i] * p[j];
  }
  Quadric& operator+=(const Quadric& o) {
    for (int i = 0; i < 10; ++i) a[i] += o.a[i];
    return *this;
  }
  double at(const Vec3& v) const {
    const double x = v.x, y = v.y, z = v.z;
    return a[0] * x * x + 2 * a[1] * x * y + 2 * a[2] * x * z + 2 * a[3] * x + a[4] * y * y +
           2 * a[5] * y * z + 2 * a[6] * y + a[7] * z * z + 2 * a[8] * z + a[9];
  }
};

// 4 sqrt(3) area / (sum of squared edges): 1 for an equilateral triangle, 0 for a needle.
double quality(const Vec3& a, const Vec3& b, const Vec3& c) {
  const double s = squared_norm(b - a) + squared_norm(c - b) + squared_norm(a - c);
  return s > 0 ? 2 * std::sqrt(3.0) * norm(cross(b - a, c - a)) / s : 0;
}

constexpr double kMinQuality = 0.1;  // a needle: about 1 : 12 for a right triangle
constexpr double kMinTurn = 0.35;    // cos of the largest turn of a triangle in one collapse (70°)
constexpr double kMinFacing = 0.2;   // cos of the largest angle to a corner's surface normal
constexpr double kMinCover = 0.9;    // the same for the surface points a triangle covers

class Collapser {
 public:
  // `frozen` (empty, or one flag a vertex): vertices that neither go nor take a collapse.
  Collapser(const TriMesh& m, double max_error, std::vector<char> frozen = {})
      : frozen_(std::move(frozen)),
        pos_(m.vertices),
        tri_(m.triangles),
        alive_(m.triangles.size(), 1),
        around_(m.vertices.size()),
        covered_(m.triangles.size()),
        farthest_(m.triangles.size(), 0),
        quadric_(m.vertices.size()),
        normal_(m.vertices.size()),
        sample_(m.vertices.size()),
        sample_normal_(m.vertices.size()),
        mark_(m.vertices.size(), 0),
        max_error2_(max_error * max_error) {
    for (std::uint32_t t = 0; t < tri_.size(); ++t) {
      const auto& f = tri_[t];
      const Vec3 n = cross(pos_[f[1]] - pos_[f[0]], pos_[f[2]] - pos_[f[0]]);
      const double area2 = norm(n);
      const Vec3 u = area2 > 0 ? n / area2 : n;
      for (std::uint32_t v : f) {
        around_[v].push_back(t);
        quadric_[v].add_plane(u, -dot(u, pos_[f[0]]), 0.5 * area2);
        normal_[v] += n;
      }
      // The triangle's centroid is a sample of the surface to cover too.
      covered_[t].push_back(static_cast<std::uint32_t>(sample_.size()));
      sample_.push_back((pos_[f[0]] + pos_[f[1]] + pos_[f[2]]) / 3);
      sample_normal_.push_back(u);
    }
    for (std::size_t v = 0; v < normal_.size(); ++v) {
      normal_[v] = normalized(normal_[v]);
      sample_[v] = pos_[v], sample_normal_[v] = normal_[v];
    }
  }

  // Sweeps over the vertices at rising thresholds of the collapse's quadric
  // error (the mean squared distance to the planes merged so far, relative to
  // the bound): flat places first, as a priority queue would order them,
  // without its heap (most of the time, with a queue).
  void run() {
    constexpr double kLevels[] = {1e-4, 1e-3, 1e-2, 0.05, 0.2, 0.5, 1, 4, 1e300};
    std::vector<std::pair<double, std::uint32_t>> options;
    // What the last look at a vertex found, while nothing near it has changed since
    // (a collapse nearby resets it): every option up to that level failed, there were
    // that many (at most 3 tried), and the cheapest option above it costs this much.
    // A look at a level with no new option, or after 3 failures (the old options sort
    // first and fail again), would find the same and is skipped; otherwise only the
    // new options are tried.
    constexpr double kUnseen = -1;
    std::vector<double> failed_level(pos_.size(), kUnseen);
    std::vector<std::uint8_t> failed_options(pos_.size(), 0);
    std::vector<double> failed_next(pos_.size(), 0);
    dirty_ = &failed_level;
    for (double level : kLevels)
      for (int sweep = 0; sweep < 4; ++sweep) {
        std::size_t collapsed = 0;
        const double bound = level * max_error2_;
        for (std::uint32_t u = 0; u < pos_.size(); ++u) {
          if (around_[u].empty() || is_frozen(u)) continue;
          const bool seen = failed_level[u] != kUnseen;
          if (seen && (failed_options[u] == 3 || failed_next[u] > bound)) continue;
          options.clear();
          double next = std::numeric_limits<double>::infinity();
          for (std::uint32_t w : ring(u)) {
            if (is_frozen(w)) continue;
            const double c = cost(u, w);
            if (c <= bound)
              options.push_back({c, w});
            else
              next = std::min(next, c);
          }
          std::sort(options.begin(), options.end());
          const std::size_t tries = std::min<std::size_t>(options.size(), 3);
          const std::size_t first = seen ? failed_options[u] : 0;
          bool done = false;
          for (std::size_t k = first; k < tries && !done; ++k)
            done = try_collapse(u, options[k].second);
          if (done) {
            ++collapsed;
          } else {
            failed_level[u] = level;
            failed_options[u] = static_cast<std::uint8_t>(tries);
            failed_next[u] = next;
          }
        }
        if (collapsed * 200 < pos_.size()) break;  // this level is about done
      }
    dirty_ = nullptr;
  }

  // The live triangles, in the input's vertex indices.
  std::vector<std::array<std::uint32_t, 3>> live_triangles() const {
    std::vector<std::array<std::uint32_t, 3>> out;
    for (std::uint32_t t = 0; t < tri_.size(); ++t)
      if (alive_[t]) out.push_back(tri_[t]);
    return out;
  }

  TriMesh result() const {
    TriMesh out;
    std::vector<std::uint32_t> index(pos_.size(), UINT32_MAX);
    for (std::uint32_t t = 0; t < tri_.size(); ++t) {
      if (!alive_[t]) continue;
      std::array<std::uint32_t, 3> f{};
      for (int k = 0; k < 3; ++k) {
        std::uint32_t& i = index[tri_[t][k]];
        if (i == UINT32_MAX) {
          i = static_cast<std::uint32_t>(out.vertices.size());
          out.vertices.push_back(pos_[tri_[t][k]]);
        }
        f[k] = i;
      }
      out.triangles.push_back(f);
    }
    return out;
  }

 private:
  // Mean squared distance of `to` from the planes that `from` and `to` stand for.
  double cost(std::uint32_t from, std::uint32_t to) const {
    Quadric q = quadric_[from];
    q += quadric_[to];
    const double weight = q.a[0] + q.a[4] + q.a[7];  // the planes' unit normals: their weights
    return weight > 0 ? q.at(pos_[to]) / weight : 0;
  }

  // The vertices sharing a triangle with v.
  // The vector is reused: it holds until the next call.
  const std::vector<std::uint32_t>& ring(std::uint32_t v) {
    ++generation_;
    ring_.clear();
    for (std::uint32_t t : around_[v])
      for (std::uint32_t w : tri_[t])
        if (w != v && mark_[w] != generation_) mark_[w] = generation_, ring_.push_back(w);
    return ring_;
  }

  static bool has(const std::array<std::uint32_t, 3>& f, std::uint32_t v) {
    return f[0] == v || f[1] == v || f[2] == v;
  }

  bool try_collapse(std::uint32_t u, std::uint32_t v) {
    // The edge still exists, with a triangle on each side.
    int sides = 0;
    for (std::uint32_t t : around_[u]) sides += has(tri_[t], v);
    if (sides != 2) return false;
    // Link condition: u and v share only the two vertices across the edge.
    const std::size_t ring_u = ring(u).size();  // marks ring(u) with generation_
    const std::uint32_t marked = generation_;
    int shared = 0;
    for (std::uint32_t t : around_[v])
      for (std::uint32_t w : tri_[t])
        if (w != u && w != v && mark_[w] == marked) mark_[w] = marked - 1, ++shared;
    ++generation_;  // ring marks are stale from here on
    // A tetrahedron (both ends of valence 3) would fold onto one double triangle.
    if (shared != 2 || (ring_u == 3 && around_[v].size() == 3)) return false;

    // Shape of the triangles that move their corner u to v.
    fan_.clear();
    for (std::uint32_t t : around_[u]) {
      const auto& f = tri_[t];
      if (has(f, v)) continue;
      std::array<Vec3, 3> p{pos_[f[0]], pos_[f[1]], pos_[f[2]]};
      const Vec3 before = cross(p[1] - p[0], p[2] - p[0]);
      const double q_before = quality(p[0], p[1], p[2]);
      for (int k = 0; k < 3; ++k)
        if (f[k] == u) p[k] = pos_[v];
      const Vec3 after = cross(p[1] - p[0], p[2] - p[0]);
      const double len = norm(after);
      if (!(len > 0) || dot(before, after) < kMinTurn * norm(before) * len) return false;
      if (quality(p[0], p[1], p[2]) < std::min(kMinQuality, q_before)) return false;
      for (std::uint32_t w : f)
        if (dot(after, normal_[w == u ? v : w]) < kMinFacing * len) return false;
      fan_.push_back({t, p, after / len});
    }
    // Distance: u and every vertex the triangles around u covered stay within
    // the bound of the new fan.
    // Each triangle keeps its farthest sample first: where a collapse fails,
    // it fails there, so those go before the rest.
    moved_.clear();
    if (!place(u)) return false;
    for (std::uint32_t t : around_[u])
      if (!covered_[t].empty() && !place(covered_[t][0])) return false;
    for (std::uint32_t t : around_[u])
      for (std::size_t i = 1; i < covered_[t].size(); ++i)
        if (!place(covered_[t][i])) return false;

    // Commit.
    for (std::uint32_t t : around_[u]) covered_[t].clear();
    for (std::uint32_t t : around_[u]) {
      auto& f = tri_[t];
      if (has(f, v)) {
        alive_[t] = 0;
        for (std::uint32_t w : f)
          if (w != u) std::erase(around_[w], t);
      } else {
        for (auto& w : f)
          if (w == u) w = v;
        around_[v].push_back(t);
      }
    }
    around_[u].clear();
    for (const Placed& m : moved_) {
      const std::uint32_t t = fan_[m.slot].triangle;
      std::vector<std::uint32_t>& c = covered_[t];
      c.push_back(m.sample);
      if (c.size() == 1 || m.distance2 > farthest_[t])
        std::swap(c.front(), c.back()), farthest_[t] = m.distance2;
    }
    quadric_[v] += quadric_[u];
    // What a collapse of a vertex reads changed within two rings of v: its
    // triangles, the link of its neighbours, the quadric of v.
    if (dirty_) {
      const std::vector<std::uint32_t> near = ring(v);
      (*dirty_)[v] = -1;
      for (std::uint32_t w : near) {
        (*dirty_)[w] = -1;
        for (std::uint32_t t : around_[w])
          for (std::uint32_t x : tri_[t]) (*dirty_)[x] = -1;
      }
    }
    return true;
  }

  // The nearest triangle of fan_ to sample w, when within the bound and
  // facing about the same way as the surface there (a triangle across a
  // crease covers neither side).
  bool place(std::uint32_t w) {
    double best = max_error2_;
    std::size_t slot = fan_.size();
    const Vec3& q = sample_[w];
    for (std::size_t i = 0; i < fan_.size(); ++i) {
      if (dot(fan_[i].normal, sample_normal_[w]) < kMinCover) continue;
      const auto& p = fan_[i].corners;
      // No nearer than the triangle's plane (margin for rounding): skip the full test.
      const double plane = dot(fan_[i].normal, q - p[0]);
      if (plane * plane > best * (1 + 1e-9)) continue;
      const double d = squared_norm(closest_on_triangle(q, p[0], p[1], p[2]) - q);
      if (d <= best) best = d, slot = i;
    }
    if (slot == fan_.size()) return false;
    moved_.push_back({w, slot, best});
    return true;
  }

  bool is_frozen(std::uint32_t v) const { return !frozen_.empty() && frozen_[v]; }

  std::vector<char> frozen_;
  std::vector<Vec3> pos_;
  std::vector<std::array<std::uint32_t, 3>> tri_;
  std::vector<char> alive_;
  std::vector<std::vector<std::uint32_t>> around_;   // vertex -> its live triangles
  std::vector<std::vector<std::uint32_t>> covered_;  // triangle -> samples it covers
  std::vector<double> farthest_;  // triangle -> squared distance of covered_[t][0]
  std::vector<Quadric> quadric_;
  std::vector<Vec3> normal_;  // the input's unit vertex normals
  // Points of the input surface to keep within the bound: its vertices
  // (index = vertex) and its triangles' centroids, with their unit normals.
  std::vector<Vec3> sample_, sample_normal_;
  std::vector<std::uint32_t> mark_;
  std::vector<std::uint32_t> ring_;
  std::vector<double>* dirty_ = nullptr;  // run()'s failed levels, reset near each collapse
  std::uint32_t generation_ = 0;
  double max_error2_;
  struct FanTriangle {
    std::uint32_t triangle;
    std::array<Vec3, 3> corners;
    Vec3 normal;
  };
  std::vector<FanTriangle> fan_;
  struct Placed {
    std::uint32_t sample;
    std::size_t slot;
    double distance2;
  };
  std::vector<Placed> moved_;
};

// The two halves of a large surface (below and above the median of its triangles' centres
// along its longest axis) simplified side by side, each alone: the vertices they share stay,
// and so do the edges between them (a strip a triangle wide is left as it was). A collapse
// in a half moves no shared vertex, so the halves still meet edge to edge, and every
// triangle of the input lies in one half, which keeps it within the bound.
TriMesh simplify_in_halves(const TriMesh& mesh, double max_error) {
  const Vec3 size = bounding_box(mesh).size();
  const int axis = size.x >= size.y && size.x >= size.z ? 0 : size.y >= size.z ? 1 : 2;
  auto centre = [&](const std::array<std::uint32_t, 3>& t) {
    const Vec3 c = mesh.vertices[t[0]] + mesh.vertices[t[1]] + mesh.vertices[t[2]];
    return axis == 0 ? c.x : axis == 1 ? c.y : c.z;
  };
  std::vector<double> centres;
  centres.reserve(mesh.triangles.size());
  for (const auto& t : mesh.triangles) centres.push_back(centre(t));
  std::vector<double> sorted = centres;
  std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(sorted.size() / 2),
                   sorted.end());
  const double median = sorted[sorted.size() / 2];
  std::vector<std::uint8_t> side_of(mesh.vertices.size(), 0);  // bit k: used by half k
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
    for (std::uint32_t v : mesh.triangles[t])
      side_of[v] |= static_cast<std::uint8_t>(centres[t] < median ? 1 : 2);
  std::array<std::vector<std::array<std::uint32_t, 3>>, 2> halves;
  auto simplify_half = [&](int k) {
    TriMesh sub;
    std::vector<std::uint32_t> local(mesh.vertices.size(), UINT32_MAX), global;
    std::vector<char> frozen;
    for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
      if ((centres[t] < median) != (k == 0)) continue;
      std::array<std::uint32_t, 3> f{};
      for (int i = 0; i < 3; ++i) {
        const std::uint32_t v = mesh.triangles[t][i];
        if (local[v] == UINT32_MAX) {
          local[v] = static_cast<std::uint32_t>(global.size());
          global.push_back(v);
          sub.vertices.push_back(mesh.vertices[v]);
          frozen.push_back(side_of[v] == 3);
        }
        f[i] = local[v];
      }
      sub.triangles.push_back(f);
    }
    Collapser c(sub, max_error, std::move(frozen));
    c.run();
    for (auto f : c.live_triangles()) {
      for (auto& v : f) v = global[v];
      halves[static_cast<std::size_t>(k)].push_back(f);
    }
  };
  std::future<void> other = std::async(std::launch::async, simplify_half, 1);
  simplify_half(0);
  other.get();
  TriMesh out;
  std::vector<std::uint32_t> index(mesh.vertices.size(), UINT32_MAX);
  for (const auto& half : halves)
    for (auto f : half) {
      for (auto& v : f) {
        if (index[v] == UINT32_MAX) {
          index[v] = static_cast<std::uint32_t>(out.vertices.size());
          out.vertices.push_back(mesh.vertices[v]);
        }
        v = index[v];
      }
      out.triangles.push_back(f);
    }
  return out;
}

}  // namespace

TriMesh simplify_closed(const TriMesh& mesh, double max_error, std::size_t halves_above) {
  if (!(max_error > 0) || mesh.triangles.size() < 8) return mesh;
  const TopologyReport before = analyze(mesh);
  if (!before.closed() || !before.consistently_oriented) return mesh;
  auto checked = [&](TriMesh out) -> std::optional<TriMesh> {
    const TopologyReport after = analyze(out);
    if (!after.closed() || !after.consistently_oriented || after.components != before.components)
      return std::nullopt;  // not expected: the checks keep it closed; stay safe
    return out;
  };
  if (mesh.triangles.size() > halves_above)
    if (auto out = checked(simplify_in_halves(mesh, max_error))) return *out;
  Collapser c(mesh, max_error);
  c.run();
  return checked(c.result()).value_or(mesh);
}

}  // namespace sherd
