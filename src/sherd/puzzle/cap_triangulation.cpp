#include "sherd/puzzle/cap_triangulation.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <queue>
#include <unordered_map>

#include "sherd/base/errors.h"

namespace sherd {
namespace {

double arc(const Vec3& a, const Vec3& b) { return std::atan2(norm(cross(a, b)), dot(a, b)); }

//! Direction of the integral of x over the polygon (half the sum of edge
//! normals times edge lengths): inside every convex polygon, and the pole of a
//! hemisphere.
Vec3 polygon_centre(const std::vector<Vec3>& p) {
  Vec3 m;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec3& a = p[i];
    const Vec3& b = p[(i + 1) % p.size()];
    m += normalized(cross(a, b)) * arc(a, b);
  }
  return normalized(m);
}

//! True if every fan triangle (c, p_i, p_i+1) turns left by a safe margin.
bool star_shaped_from(const std::vector<Vec3>& p, const Vec3& c) {
  if (norm(c) < 0.5) return false;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec3& a = p[i];
    const Vec3& b = p[(i + 1) % p.size()];
    // Sine of the angular distance of c from the edge's great circle.
    if (orient(a, b, c) / norm(cross(a, b)) < 1e-6) return false;
    if (dot(c, a) < -0.999) return false;
  }
  return true;
}

//! Higher for rounder triangles; used to pick the best ear first.
double roundness(const Vec3& a, const Vec3& b, const Vec3& c) {
  return orient(a, b, c) / (squared_norm(a - b) + squared_norm(b - c) + squared_norm(c - a));
}

std::vector<std::array<int, 3>> ear_clip(const std::vector<Vec3>& p) {
  const int n = static_cast<int>(p.size());
  std::vector<int> prev(n), next(n);
  for (int i = 0; i < n; ++i) {
    prev[i] = (i + n - 1) % n;
    next[i] = (i + 1) % n;
  }
  auto ear_quality = [&](int i) {
    const Vec3 &a = p[prev[i]], &b = p[i], &c = p[next[i]];
    if (orient(a, b, c) <= 1e-15) return -1.0;
    for (int v = next[next[i]]; v != prev[i]; v = next[v]) {
      const Vec3& q = p[v];
      // Closed test: a vertex on the diagonal blocks the ear too.
      if (orient(a, b, q) >= -1e-15 && orient(b, c, q) >= -1e-15 && orient(c, a, q) >= -1e-15)
        return -1.0;
    }
    return roundness(a, b, c);
  };
  std::vector<double> quality(n);
  for (int i = 0; i < n; ++i) quality[i] = ear_quality(i);
  std::vector<std::array<int, 3>> triangles;
  int start = 0;
  for (int left = n; left > 3; --left) {
    int best = -1;
    int i = start;
    do {
      if (quality[i] > 0 && (best < 0 || quality[i] > quality[best])) best = i;
      i = next[i];
    } while (i != start);
    if (best < 0)
      throw GeometryError(fmt::format(
          "sector outline: no ear left to clip with {} of {} vertices remaining; the outline is "
          "not a simple "
          "counter-clockwise spherical polygon (check the fragment for self-intersections)",
          left, n));
    triangles.push_back({prev[best], best, next[best]});
    next[prev[best]] = next[best];
    prev[next[best]] = prev[best];
    start = next[best];
    quality[prev[best]] = ear_quality(prev[best]);
    quality[next[best]] = ear_quality(next[best]);
  }
  int a = start, b = next[a], c = next[b];
  if (orient(p[a], p[b], p[c]) <= 0)
    throw GeometryError(
        "sector outline: the last ear is flipped; the outline is not a simple counter-clockwise "
        "spherical polygon");
  triangles.push_back({a, b, c});
  return triangles;
}

std::uint64_t edge_key(int u, int v) {
  if (u > v) std::swap(u, v);
  return (static_cast<std::uint64_t>(u) << 32) | static_cast<std::uint32_t>(v);
}

}  // namespace

double solid_angle(const Vec3& a, const Vec3& b, const Vec3& c) {
  return 2 * std::atan2(orient(a, b, c), 1 + dot(a, b) + dot(b, c) + dot(c, a));
}

CapTriangulation triangulate_spherical_polygon(const std::vector<Vec3>& outline) {
  CapTriangulation cap;
  cap.directions = outline;
  const Vec3 c = polygon_centre(outline);
  if (star_shaped_from(outline, c)) {
    const int n = static_cast<int>(outline.size());
    cap.directions.push_back(c);
    for (int i = 0; i < n; ++i) cap.triangles.push_back({n, i, (i + 1) % n});
    return cap;
  }
  cap.triangles = ear_clip(outline);
  return cap;
}

void refine_cap(CapTriangulation& cap, int outline_size, double max_edge_rad) {
  auto& d = cap.directions;
  auto& tris = cap.triangles;
  // Triangles next to a long outline edge can never get short edges; their
  // splits are bounded by area so the refinement always ends.
  const double min_area = 0.2 * std::sqrt(3.0) / 4 * max_edge_rad * max_edge_rad;
  std::unordered_map<std::uint64_t, std::vector<int>> adjacent;
  auto link = [&](int t) {
    for (int k = 0; k < 3; ++k) adjacent[edge_key(tris[t][k], tris[t][(k + 1) % 3])].push_back(t);
  };
  auto unlink = [&](int t) {
    for (int k = 0; k < 3; ++k) {
      auto& list = adjacent[edge_key(tris[t][k], tris[t][(k + 1) % 3])];
      list.erase(std::find(list.begin(), list.end(), t));
    }
  };
  for (int t = 0; t < static_cast<int>(tris.size()); ++t) link(t);
  auto longest_edge = [&](int t) {
    double best = 0;
    for (int k = 0; k < 3; ++k) best = std::max(best, arc(d[tris[t][k]], d[tris[t][(k + 1) % 3]]));
    return best;
  };
  auto is_outline_edge = [&](int u, int v) {
    if (u >= outline_size || v >= outline_size) return false;
    return (u + 1) % outline_size == v || (v + 1) % outline_size == u;
  };
  // Longest edge first; ties by key, so the result never depends on hash
  // order. Entries go stale when their edge is split; they are checked when
  // popped, and every new triangle pushes its edges again.
  using Entry = std::pair<double, std::uint64_t>;
  auto later = [](const Entry& a, const Entry& b) {
    return a.first < b.first || (a.first == b.first && a.second > b.second);
  };
  std::priority_queue<Entry, std::vector<Entry>, decltype(later)> queue(later);
  auto push_edges = [&](int t) {
    for (int k = 0; k < 3; ++k) {
      const int u = tris[t][k], v = tris[t][(k + 1) % 3];
      const double len = arc(d[u], d[v]);
      if (len > max_edge_rad && !is_outline_edge(u, v)) queue.push({len, edge_key(u, v)});
    }
  };
  for (int t = 0; t < static_cast<int>(tris.size()); ++t) push_edges(t);
  for (int splits = 0; splits < 200000 && !queue.empty();) {
    const auto [len, key] = queue.top();
    queue.pop();
    auto it = adjacent.find(key);
    if (it == adjacent.end() || it->second.size() != 2) continue;
    bool ok = true;
    for (int t : it->second)
      if (longest_edge(t) > len * (1 + 1e-12) &&
          std::abs(solid_angle(d[tris[t][0]], d[tris[t][1]], d[tris[t][2]])) < min_area)
        ok = false;
    if (!ok) continue;
    ++splits;
    const int u = static_cast<int>(key >> 32), v = static_cast<int>(key & 0xffffffffu);
    const int m = static_cast<int>(d.size());
    d.push_back(normalized(d[u] + d[v]));
    const std::vector<int> list = it->second;
    for (int t : list) {
      unlink(t);
      auto tri = tris[t];
      // Rotate so the split edge comes first: (x, y, w) with {x, y} = {u, v}.
      while (!((tri[0] == u && tri[1] == v) || (tri[0] == v && tri[1] == u)))
        tri = {tri[1], tri[2], tri[0]};
      tris[t] = {tri[0], m, tri[2]};
      tris.push_back({m, tri[1], tri[2]});
      const int t2 = static_cast<int>(tris.size()) - 1;
      link(t);
      link(t2);
      push_edges(t);
      push_edges(t2);
    }
    adjacent.erase(key);
  }
}

}  // namespace sherd
