#include "sherd/mesh/winding.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

namespace sherd {
double triangle_solid_angle(const Vec3& a, const Vec3& b, const Vec3& c) {
  const double la = norm(a), lb = norm(b), lc = norm(c);
  const double numerator = dot(a, cross(b, c));
  const double denominator = la * lb * lc + dot(a, b) * lc + dot(a, c) * lb + dot(b, c) * la;
  return 2 * std::atan2(numerator, denominator);
}

WindingNumber::WindingNumber(const TriMesh& soup, double beta)
    : bvh_(build_bvh(soup)), beta_(beta) {
  clusters_.resize(bvh_.nodes.size());
  if (!bvh_.empty()) fit(0);
}

WindingNumber::Cluster WindingNumber::fit(std::uint32_t node) {
  const Bvh::Node& n = bvh_.nodes[node];
  Cluster c;
  Vec3 weighted;
  if (n.count > 0) {
    for (std::uint32_t i = n.first; i < n.first + n.count; ++i) {
      const Bvh::Tri& t = bvh_.tris[i];
      const Vec3 an = cross(t.b - t.a, t.c - t.a) * 0.5;
      const double a = norm(an);
      c.normal += an;
      c.area += a;
      weighted += (t.a + t.b + t.c) * (a / 3);
    }
  } else {
    for (std::uint32_t child : {n.first, n.first + 1}) {
      const Cluster k = fit(child);
      c.normal += k.normal;
      c.area += k.area;
      weighted += k.centre * k.area;
    }
  }
  // The dipole sits at the area-weighted centroid (the first-order term's
  // error is smallest there); the radius reaches the box's farthest corner
  // from it, so every point of the cluster lies within it.
  c.centre = c.area > 0 ? weighted / c.area : (n.lo + n.hi) * 0.5;
  for (int k = 0; k < 8; ++k) {
    const Vec3 corner{k & 1 ? n.hi.x : n.lo.x, k & 2 ? n.hi.y : n.lo.y, k & 4 ? n.hi.z : n.lo.z};
    c.radius = std::max(c.radius, norm(corner - c.centre));
  }
  clusters_[node] = c;
  return c;
}

double WindingNumber::operator()(const Vec3& q) const {
  if (bvh_.empty()) return 0;
  double total = 0;
  std::array<std::uint32_t, 128> stack{};
  std::size_t top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const std::uint32_t id = stack[--top];
    const Bvh::Node& n = bvh_.nodes[id];
    const Cluster& c = clusters_[id];
    const Vec3 d = c.centre - q;
    const double r = norm(d);
    if (r > beta_ * c.radius) {
      total += dot(c.normal, d) / (r * r * r);  // the cluster as a dipole
      continue;
    }
    if (n.count > 0) {
      for (std::uint32_t i = n.first; i < n.first + n.count; ++i) {
        const Bvh::Tri& t = bvh_.tris[i];
        total += triangle_solid_angle(t.a - q, t.b - q, t.c - q);
      }
    } else if (top + 2 <= stack.size()) {
      stack[top++] = n.first;
      stack[top++] = n.first + 1;
    }
  }
  return total / (4 * std::numbers::pi);
}

double WindingNumber::brute_force(const TriMesh& soup, const Vec3& q) {
  double total = 0;
  for (const auto& t : soup.triangles)
    total += triangle_solid_angle(soup.vertices[t[0]] - q, soup.vertices[t[1]] - q,
                                  soup.vertices[t[2]] - q);
  return total / (4 * std::numbers::pi);
}

}  // namespace sherd
