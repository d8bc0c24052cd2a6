#pragma once

// Small meshes the mesh tests share.
#include <algorithm>
#include <array>
#include <map>
#include <utility>
#include <vector>

#include "sherd/mesh/mesh.h"
#include "sherd/mesh/weld.h"

namespace sherd::test {

//! Closed, outward-oriented cube of side s with its lowest corner at o.
inline TriMesh cube(Vec3 o = {}, double s = 1) {
  TriMesh m;
  for (int i = 0; i < 8; ++i)
    m.vertices.push_back(o + Vec3{double(i & 1), double((i >> 1) & 1), double((i >> 2) & 1)} * s);
  m.triangles = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                 {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  return m;
}

// A prism: convex quads in the (x, z) plane that share whole edges, extruded from
// y = -h to y = h into one closed solid, faces outward.
inline TriMesh extruded_quads(const std::vector<std::array<std::pair<double, double>, 4>>& quads,
                              double h) {
  TriMesh m;
  auto add = [&](Vec3 a, Vec3 b, Vec3 c, const Vec3& out) {
    if (dot(cross(b - a, c - a), out) < 0) std::swap(b, c);
    const auto i = static_cast<std::uint32_t>(m.vertices.size());
    m.vertices.insert(m.vertices.end(), {a, b, c});
    m.triangles.push_back({i, i + 1, i + 2});
  };
  std::map<std::pair<std::pair<double, double>, std::pair<double, double>>, int> uses;
  for (const auto& q : quads)
    for (int k = 0; k < 4; ++k) ++uses[std::minmax(q[k], q[(k + 1) % 4])];
  for (const auto& q : quads) {
    auto at = [&](int k, double y) { return Vec3{q[k].first, y, q[k].second}; };
    for (double y : {-h, h}) {
      add(at(0, y), at(1, y), at(2, y), {0, y, 0});
      add(at(0, y), at(2, y), at(3, y), {0, y, 0});
    }
    const double cx = (q[0].first + q[2].first) / 2, cz = (q[0].second + q[2].second) / 2;
    for (int k = 0; k < 4; ++k) {
      const int l = (k + 1) % 4;
      if (uses[std::minmax(q[k], q[l])] > 1) continue;  // inside the profile
      const Vec3 out{(q[k].first + q[l].first) / 2 - cx, 0, (q[k].second + q[l].second) / 2 - cz};
      add(at(k, -h), at(l, -h), at(l, h), out);
      add(at(k, -h), at(l, h), at(k, h), out);
    }
  }
  return weld(m);
}

// A slab (x 80 to 90, z -60 to 60) and, 3 mm behind it, a tail (x 93 to 100, z `bottom` to
// 40) joined to it by a bridge at z 30 to 40 only; y from -depth to depth. One closed solid.
inline TriMesh tail_behind_slab(double depth = 10, double bottom = -50) {
  using Q = std::array<std::pair<double, double>, 4>;
  return extruded_quads({Q{{{80, -60}, {90, -60}, {90, 30}, {80, 30}}},  // slab, below the bridge
                         Q{{{80, 30}, {90, 30}, {90, 40}, {80, 40}}},    // slab, beside it
                         Q{{{80, 40}, {90, 40}, {90, 60}, {80, 60}}},    // slab, above it
                         Q{{{90, 30}, {93, 30}, {93, 40}, {90, 40}}},    // the bridge
                         Q{{{93, bottom}, {100, bottom}, {100, 30}, {93, 30}}},  // the tail
                         Q{{{93, 30}, {100, 30}, {100, 40}, {93, 40}}}},         // the tail's root
                        depth);
}

}  // namespace sherd::test
