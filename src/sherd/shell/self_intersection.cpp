// Self-intersection count for scan reports: box queries on the mesh BVH and
// segment/triangle crossing tests (coplanar overlaps are not counted).
#include <algorithm>
#include <vector>

#include "sherd/mesh/raycast.h"
#include "sherd/shell/repair.h"

namespace sherd {
namespace {

bool segment_crosses(Vec3 p, Vec3 q, Vec3 a, Vec3 b, Vec3 c) {
  Vec3 d = q - p, e1 = b - a, e2 = c - a;
  Vec3 h = cross(d, e2);
  double det = dot(e1, h);
  double scale = norm(e1) * norm(e2) * norm(d);
  if (std::abs(det) <= 1e-12 * scale) return false;  // parallel or coplanar
  Vec3 s = p - a;
  double u = dot(s, h) / det;
  if (u < 0 || u > 1) return false;
  Vec3 qv = cross(s, e1);
  double v = dot(d, qv) / det;
  if (v < 0 || u + v > 1) return false;
  double t = dot(e2, qv) / det;
  return t > 1e-9 && t < 1 - 1e-9;
}

bool triangles_cross(const Bvh::Tri& x, const Bvh::Tri& y) {
  const Vec3 xs[3] = {x.a, x.b, x.c}, ys[3] = {y.a, y.b, y.c};
  for (int k = 0; k < 3; ++k) {
    if (segment_crosses(xs[k], xs[(k + 1) % 3], y.a, y.b, y.c)) return true;
    if (segment_crosses(ys[k], ys[(k + 1) % 3], x.a, x.b, x.c)) return true;
  }
  return false;
}

bool boxes_overlap(Vec3 lo1, Vec3 hi1, Vec3 lo2, Vec3 hi2) {
  return lo1.x <= hi2.x && lo2.x <= hi1.x && lo1.y <= hi2.y && lo2.y <= hi1.y && lo1.z <= hi2.z &&
         lo2.z <= hi1.z;
}

}  // namespace

std::size_t count_self_intersections(const TriMesh& mesh, std::size_t samples,
                                     std::size_t* tested) {
  std::size_t n = mesh.triangles.size();
  if (tested) *tested = 0;
  if (n < 2) return 0;
  Bvh bvh = build_bvh(mesh);
  std::vector<std::uint32_t> slot(n);  // position of each original triangle in bvh.tris
  for (std::uint32_t i = 0; i < bvh.ids.size(); ++i) slot[bvh.ids[i]] = i;
  std::size_t stride = samples == 0 || samples >= n ? 1 : n / samples;
  auto sampled = [&](std::size_t t) { return t % stride == 0; };
  std::size_t count = 0, done = 0;
  std::vector<std::uint32_t> stack;
  for (std::size_t t = 0; t < n; t += stride) {
    ++done;
    const Bvh::Tri& tri = bvh.tris[slot[t]];
    Vec3 lo{std::min({tri.a.x, tri.b.x, tri.c.x}), std::min({tri.a.y, tri.b.y, tri.c.y}),
            std::min({tri.a.z, tri.b.z, tri.c.z})};
    Vec3 hi{std::max({tri.a.x, tri.b.x, tri.c.x}), std::max({tri.a.y, tri.b.y, tri.c.y}),
            std::max({tri.a.z, tri.b.z, tri.c.z})};
    const auto& vt = mesh.triangles[t];
    stack.assign(1, 0);
    while (!stack.empty()) {
      const Bvh::Node& node = bvh.nodes[stack.back()];
      stack.pop_back();
      if (!boxes_overlap(lo, hi, node.lo, node.hi)) continue;
      if (node.count == 0) {
        stack.push_back(node.first);
        stack.push_back(node.first + 1);
        continue;
      }
      for (std::uint32_t i = node.first; i < node.first + node.count; ++i) {
        std::uint32_t other = bvh.ids[i];
        if (other == t || (sampled(other) && other < t)) continue;
        const auto& vo = mesh.triangles[other];
        bool shares = false;
        for (auto a : vt)
          for (auto b : vo) shares = shares || a == b;
        if (!shares && triangles_cross(tri, bvh.tris[i])) ++count;
      }
    }
  }
  if (tested) *tested = done;
  return count;
}

}  // namespace sherd
