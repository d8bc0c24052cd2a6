#include "sherd/mesh/winding_band.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <optional>
#include <unordered_map>

#include "sherd/base/parallel.h"
#include "sherd/mesh/raycast.h"
#include "sherd/mesh/winding.h"

namespace sherd {
namespace {

// Whether segment ab meets triangle t, within eps mm: a segment through an
// edge or a vertex, or lying in the triangle's plane, meets it. Erring towards
// "meets" only splits a region in two; the other way would join an inside to
// an outside.
bool meets(const Bvh::Tri& t, const Vec3& a, const Vec3& b, double eps) {
  const Vec3 n = cross(t.b - t.a, t.c - t.a);
  const double len = norm(n);
  if (!(len > 0)) return false;  // no area: no solid angle, nothing to cross
  const Vec3 u = n / len;
  const double da = dot(u, a - t.a), db = dot(u, b - t.a);
  if ((da > eps && db > eps) || (da < -eps && db < -eps)) return false;
  Vec3 x = a;
  if (std::abs(da - db) > eps) x = a + (b - a) * (da / (da - db));
  // x on the plane (or a, when ab lies in it): inside the triangle, edges widened by eps.
  const std::array<const Vec3*, 3> v = {&t.a, &t.b, &t.c};
  for (int k = 0; k < 3; ++k) {
    const Vec3& p = *v[k];
    const Vec3& q = *v[(k + 1) % 3];
    const Vec3 e = q - p;
    const double el = norm(e);
    if (!(el > 0)) continue;
    // Signed distance of x from the edge's line, in the plane, positive inside.
    if (dot(cross(e, x - p), u) / el < -eps) {
      if (std::abs(da - db) > eps) return false;
      // In the plane: the segment may still cross the triangle elsewhere; say it meets.
      return true;
    }
  }
  return true;
}

bool segment_meets(const Bvh& bvh, const Vec3& a, const Vec3& b, double eps) {
  if (bvh.empty()) return false;
  const Vec3 lo{std::min(a.x, b.x) - eps, std::min(a.y, b.y) - eps, std::min(a.z, b.z) - eps};
  const Vec3 hi{std::max(a.x, b.x) + eps, std::max(a.y, b.y) + eps, std::max(a.z, b.z) + eps};
  std::array<std::uint32_t, 128> stack{};
  std::size_t top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Bvh::Node& n = bvh.nodes[stack[--top]];
    if (n.hi.x < lo.x || n.lo.x > hi.x || n.hi.y < lo.y || n.lo.y > hi.y || n.hi.z < lo.z ||
        n.lo.z > hi.z)
      continue;
    if (n.count > 0) {
      for (std::uint32_t i = n.first; i < n.first + n.count; ++i)
        if (meets(bvh.tris[i], a, b, eps)) return true;
    } else if (top + 2 <= stack.size()) {
      stack[top++] = n.first;
      stack[top++] = n.first + 1;
    } else {
      return true;  // deeper than the stack: say it meets (only ever splits)
    }
  }
  return false;
}

std::uint32_t find(std::vector<std::uint32_t>& parent, std::uint32_t i) {
  while (parent[i] != i) {
    parent[i] = parent[parent[i]];
    i = parent[i];
  }
  return i;
}

// Evaluates fn(i) for i in [0, n) on every core, in chunks (one task per item is too fine).
template <class Fn>
void chunked(std::size_t n, Fn&& fn) {
  constexpr std::size_t kChunk = 1024;
  parallel_for((n + kChunk - 1) / kChunk, 0, [&](std::size_t c) {
    for (std::size_t i = c * kChunk; i < std::min(n, (c + 1) * kChunk); ++i) fn(i);
  });
}

}  // namespace

std::optional<std::vector<char>> loose_triangles(const TriMesh& soup) {
  struct Hash {
    std::size_t operator()(const Vec3& v) const {
      std::size_t h = std::hash<double>{}(v.x);
      h = h * 1000003u ^ std::hash<double>{}(v.y);
      return h * 1000003u ^ std::hash<double>{}(v.z);
    }
  };
  struct Equal {
    bool operator()(const Vec3& a, const Vec3& b) const {
      return a.x == b.x && a.y == b.y && a.z == b.z;
    }
  };
  std::unordered_map<Vec3, std::uint32_t, Hash, Equal> ids;
  std::vector<std::uint32_t> id(soup.vertices.size());
  for (std::size_t i = 0; i < soup.vertices.size(); ++i)
    id[i] = ids.emplace(soup.vertices[i], static_cast<std::uint32_t>(ids.size())).first->second;
  // Each edge's uses, one direction counted +1 and the other -1.
  std::unordered_map<std::uint64_t, int> uses;
  auto edges = [&](const std::array<std::uint32_t, 3>& t, auto&& fn) {
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t a = id[t[static_cast<std::size_t>(k)]],
                          b = id[t[static_cast<std::size_t>((k + 1) % 3)]];
      if (a == b) continue;
      fn((static_cast<std::uint64_t>(std::min(a, b)) << 32) | std::max(a, b), a < b ? 1 : -1);
    }
  };
  for (const auto& t : soup.triangles) edges(t, [&](std::uint64_t key, int c) { uses[key] += c; });
  std::size_t open = 0;
  for (const auto& u : uses) open += u.second != 0;
  std::vector<char> loose(soup.triangles.size(), 0);
  // A triangle every edge of which is used more in its own direction than in the other (a fin
  // hanging on an edge: its free edges and the one it hangs on) is set apart; never one whose
  // removal would open an edge (the rim of a hole: that would unravel the surface).
  for (bool changed = open > 0; changed && open > 0;) {
    changed = false;
    for (std::size_t i = 0; i < soup.triangles.size(); ++i) {
      if (loose[i]) continue;
      bool hangs = true, any = false;
      edges(soup.triangles[i], [&](std::uint64_t key, int c) {
        any = true;
        if (uses[key] * c <= 0) hangs = false;
      });
      if (!hangs || !any) continue;
      loose[i] = 1;
      changed = true;
      edges(soup.triangles[i], [&](std::uint64_t key, int c) {
        if ((uses[key] -= c) == 0) --open;
      });
    }
  }
  if (open > 0) return std::nullopt;
  return loose;
}

bool closed_as_chain(const TriMesh& soup) {
  auto loose = loose_triangles(soup);
  return loose && std::none_of(loose->begin(), loose->end(), [](char c) { return c != 0; });
}

BandInside winding_band_inside(const TriMesh& soup, const std::vector<BandPoint>& band,
                               double spacing) {
  BandInside out;
  const std::size_t n = band.size();
  out.inside.assign(n, 0);
  if (n == 0 || soup.triangles.empty()) return out;
  const std::optional<std::vector<char>> loose = loose_triangles(soup);
  if (!loose) {
    const WindingNumber winding(soup);
    chunked(n, [&](std::size_t i) { out.inside[i] = winding(band[i].p) > 0.5; });
    out.evaluations = n;
    return out;
  }
  // The closed part's winding number is an integer, constant between its triangles; the loose
  // triangles' (a few fins) is added at every point, from a tree of their own.
  TriMesh closed, hanging;
  closed.vertices = hanging.vertices = soup.vertices;
  for (std::size_t i = 0; i < soup.triangles.size(); ++i)
    ((*loose)[i] ? hanging : closed).triangles.push_back(soup.triangles[i]);
  std::vector<double> extra(n, 0);
  if (!hanging.triangles.empty()) {
    const WindingNumber fins(hanging);
    chunked(n, [&](std::size_t i) { extra[i] = fins(band[i].p); });
  }
  const WindingNumber winding(closed);
  std::vector<double> value(n, 0);
  auto evaluate_all = [&](const std::vector<std::uint32_t>& which) {
    chunked(which.size(), [&](std::size_t i) { value[which[i]] = winding(band[which[i]].p); });
    for (std::uint32_t i : which) out.inside[i] = value[i] + extra[i] > 0.5;
    out.evaluations += which.size();
  };

  // Neighbours are joined unless the segment between them meets a triangle; it can only when
  // both lie within a spacing of one (the crossing is on the segment). The margin is wide:
  // the band's distances are single precision, and a level set's far band voxels may be
  // measured to nearby triangles only; testing a segment too many costs little.
  const Bvh bvh = build_bvh(closed);
  const double eps = 1e-4 * spacing;
  const auto near = static_cast<float>(1.5 * spacing);
  std::vector<std::uint8_t> joined(n, 0);
  chunked(n, [&](std::size_t i) {
    std::uint8_t bits = 0;
    for (int k = 0; k < 3; ++k) {
      const std::int32_t j = band[i].next[k];
      if (j < 0) continue;
      const auto& q = band[static_cast<std::size_t>(j)];
      if (band[i].distance > near || q.distance > near || !segment_meets(bvh, band[i].p, q.p, eps))
        bits = static_cast<std::uint8_t>(bits | (1u << k));
    }
    joined[i] = bits;
  });
  std::vector<std::uint32_t> parent(n);
  std::iota(parent.begin(), parent.end(), 0u);
  for (std::size_t i = 0; i < n; ++i)
    for (int k = 0; k < 3; ++k)
      if (joined[i] & (1u << k)) {
        const std::uint32_t a = find(parent, static_cast<std::uint32_t>(i));
        const std::uint32_t b = find(parent, static_cast<std::uint32_t>(band[i].next[k]));
        if (a != b) parent[std::max(a, b)] = std::min(a, b);
      }

  // Each region's samples: its first and last point and the one farthest from the triangles
  // (where the tree's error is least).
  std::vector<std::uint32_t> region(n);
  std::vector<std::array<std::uint32_t, 3>> samples;
  std::vector<std::uint32_t> region_of_root(n, UINT32_MAX);
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t r = find(parent, static_cast<std::uint32_t>(i));
    if (region_of_root[r] == UINT32_MAX) {
      region_of_root[r] = static_cast<std::uint32_t>(samples.size());
      samples.push_back({static_cast<std::uint32_t>(i), static_cast<std::uint32_t>(i),
                         static_cast<std::uint32_t>(i)});
    }
    auto& s = samples[region_of_root[r]];
    region[i] = region_of_root[r];
    s[1] = static_cast<std::uint32_t>(i);
    if (band[i].distance > band[s[2]].distance) s[2] = static_cast<std::uint32_t>(i);
  }
  out.regions = samples.size();
  std::vector<std::uint32_t> sampled;
  for (const auto& s : samples)
    for (std::size_t k = 0; k < 3; ++k)
      if (std::find(s.begin(), s.begin() + static_cast<long>(k), s[k]) ==
          s.begin() + static_cast<long>(k))
        sampled.push_back(s[k]);
  evaluate_all(sampled);
  // A region agrees when its samples round to one integer, each within a quarter of it.
  std::vector<char> agrees(samples.size(), 1);
  std::vector<double> region_winding(samples.size(), 0);
  for (std::size_t r = 0; r < samples.size(); ++r) {
    const double first = std::round(value[samples[r][0]]);
    for (std::uint32_t i : samples[r])
      if (std::round(value[i]) != first || std::abs(value[i] - first) > 0.25) agrees[r] = 0;
    region_winding[r] = first;
  }
  std::vector<std::uint32_t> rest;
  for (std::size_t i = 0; i < n; ++i) {
    if (agrees[region[i]])
      out.inside[i] = region_winding[region[i]] + extra[i] > 0.5;
    else if (std::find(samples[region[i]].begin(), samples[region[i]].end(), i) ==
             samples[region[i]].end())
      rest.push_back(static_cast<std::uint32_t>(i));
  }
  evaluate_all(rest);
  return out;
}

}  // namespace sherd
