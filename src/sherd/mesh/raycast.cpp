#include "sherd/mesh/raycast.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>

namespace sherd {
namespace {

constexpr std::size_t kLeafSize = 4;

void grow(Vec3& lo, Vec3& hi, const Vec3& p) {
  lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)};
  hi = {std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
}

// Centroids travel with their triangle ids, so the median splits move small
// records through memory in order instead of chasing indices.
struct Item {
  float c[3];
  std::uint32_t id;
};

struct Builder {
  const std::vector<Bvh::Tri>& src;
  std::vector<Item> items;
  std::vector<Bvh::Node>& nodes;

  void build(std::uint32_t node, std::uint32_t begin, std::uint32_t end, int depth) {
    float lo[3] = {1e30f, 1e30f, 1e30f}, hi[3] = {-1e30f, -1e30f, -1e30f};
    for (std::uint32_t i = begin; i < end; ++i)
      for (int k = 0; k < 3; ++k)
        lo[k] = std::min(lo[k], items[i].c[k]), hi[k] = std::max(hi[k], items[i].c[k]);
    float ext[3] = {hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]};
    if (end - begin <= kLeafSize || (ext[0] <= 0 && ext[1] <= 0 && ext[2] <= 0)) {
      Vec3 blo{1e300, 1e300, 1e300}, bhi{-1e300, -1e300, -1e300};
      for (std::uint32_t i = begin; i < end; ++i) {
        const Bvh::Tri& t = src[items[i].id];
        grow(blo, bhi, t.a);
        grow(blo, bhi, t.b);
        grow(blo, bhi, t.c);
      }
      nodes[node] = {blo, bhi, begin, end - begin};
      return;
    }
    int axis = ext[0] >= ext[1] && ext[0] >= ext[2] ? 0 : (ext[1] >= ext[2] ? 1 : 2);
    // Split at the middle of the centroid box (one linear pass); fall back to
    // the median when that leaves too lopsided a split.
    float cut = lo[axis] + 0.5f * ext[axis];
    auto split = std::partition(items.begin() + begin, items.begin() + end,
                                [axis, cut](const Item& it) { return it.c[axis] < cut; });
    auto mid = static_cast<std::uint32_t>(split - items.begin());
    std::uint32_t n = end - begin;
    // Past depth 48 only medians, so the tree stays under the traversal stacks' 128.
    if (mid - begin < n / 8 || end - mid < n / 8 || depth > 48) {
      mid = begin + n / 2;
      std::nth_element(items.begin() + begin, items.begin() + mid, items.begin() + end,
                       [axis](const Item& a, const Item& b) { return a.c[axis] < b.c[axis]; });
    }
    auto left = static_cast<std::uint32_t>(nodes.size());
    nodes.push_back({});
    nodes.push_back({});
    build(left, begin, mid, depth + 1);
    build(left + 1, mid, end, depth + 1);
    // Bounds bottom-up: children are done, no second pass over the triangles.
    Vec3 blo = nodes[left].lo, bhi = nodes[left].hi;
    grow(blo, bhi, nodes[left + 1].lo);
    grow(blo, bhi, nodes[left + 1].hi);
    nodes[node] = {blo, bhi, left, 0};
  }
};

// Slab test; returns the entry distance or +inf when the ray misses.
// NaN (0 * inf on a slab plane) must not shrink the interval: std::max(t0, x)
// and std::min(t1, x) keep t0 and t1 when x is NaN.
double hit_box(const Bvh::Node& n, const Vec3& o, const Vec3& inv, double tmax) {
  double t0 = 0, t1 = tmax;
  for (int k = 0; k < 3; ++k) {
    const double a = (n.lo[k] - o[k]) * inv[k], b = (n.hi[k] - o[k]) * inv[k];
    t0 = std::max(t0, std::min(a, b));
    t1 = std::min(t1, std::max(a, b));
  }
  return t0 > t1 ? std::numeric_limits<double>::infinity() : t0;
}

// Möller-Trumbore, both faces; t of the hit or a negative value.
double hit_triangle(const Bvh::Tri& t, const Vec3& o, const Vec3& d) {
  Vec3 e1 = t.b - t.a, e2 = t.c - t.a;
  Vec3 p = cross(d, e2);
  double det = dot(e1, p);
  if (det == 0) return -1;
  double inv = 1 / det;
  Vec3 s = o - t.a;
  double u = dot(s, p) * inv;
  if (u < 0 || u > 1) return -1;
  Vec3 q = cross(s, e1);
  double v = dot(d, q) * inv;
  if (v < 0 || u + v > 1) return -1;
  return dot(e2, q) * inv;
}

// Visits the boxes the ray origin + t dir (0 < t < tmax) passes through and
// calls hit(t) for each triangle it meets there. tmax is read at every box, so
// a caller may shrink it as it goes; nearest_first then visits the nearer
// child box first, so that it shrinks sooner. A box is tested once, when its
// parent is opened; its entry distance travels on the stack and is checked
// against tmax again when it is taken off (a box entered before tmax is still
// hit after tmax shrinks, as long as it is entered before the new tmax).
template <class Hit>
void walk_ray(const Bvh& bvh, const Vec3& origin, const Vec3& dir, const double& tmax,
              bool nearest_first, Hit&& hit) {
  if (bvh.empty()) return;
  const double inf = std::numeric_limits<double>::infinity();
  const Vec3 inv{1 / dir.x, 1 / dir.y, 1 / dir.z};
  struct Entry {
    std::uint32_t node;
    double t;
  };
  std::array<Entry, 128> stack;
  std::size_t top = 0;
  const double t_root = hit_box(bvh.nodes[0], origin, inv, tmax);
  if (t_root == inf) return;
  stack[top++] = {0, t_root};
  while (top > 0) {
    const Entry e = stack[--top];
    if (e.t > tmax) continue;
    const Bvh::Node& n = bvh.nodes[e.node];
    if (n.count > 0) {
      for (std::uint32_t i = n.first; i < n.first + n.count; ++i) {
        const double t = hit_triangle(bvh.tris[i], origin, dir);
        if (t > 0 && t < tmax) hit(t);
      }
      continue;
    }
    const double tl = hit_box(bvh.nodes[n.first], origin, inv, tmax);
    const double tr = hit_box(bvh.nodes[n.first + 1], origin, inv, tmax);
    // The child to visit first goes on the stack last.
    const bool left_first = !nearest_first || tl <= tr;
    const Entry l{n.first, tl}, r{n.first + 1, tr};
    const Entry& first = left_first ? l : r;
    const Entry& second = left_first ? r : l;
    if (second.t != inf) stack[top++] = second;
    if (first.t != inf) stack[top++] = first;
  }
}

double box_distance2(const Bvh::Node& n, const Vec3& p) {
  double s = 0;
  for (int k = 0; k < 3; ++k) {
    double d = std::max({n.lo[k] - p[k], 0.0, p[k] - n.hi[k]});
    s += d * d;
  }
  return s;
}

// Parity of the crossings along one direction, with double hits on shared
// edges counted once.
bool odd_crossings(const Bvh& bvh, const Vec3& p, const Vec3& dir, double tol) {
  auto hits = ray_hits(bvh, p, dir);
  std::size_t n = 0;
  for (std::size_t i = 0; i < hits.size(); ++i)
    if (i == 0 || hits[i] - hits[i - 1] > tol) ++n;
  return n % 2 == 1;
}

}  // namespace

// Closest point on triangle abc to p (Ericson, Real-Time Collision Detection 5.1.5).
Vec3 closest_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  Vec3 ab = b - a, ac = c - a, ap = p - a;
  double d1 = dot(ab, ap), d2 = dot(ac, ap);
  if (d1 <= 0 && d2 <= 0) return a;
  Vec3 bp = p - b;
  double d3 = dot(ab, bp), d4 = dot(ac, bp);
  if (d3 >= 0 && d4 <= d3) return b;
  double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + ab * (d1 / (d1 - d3));
  Vec3 cp = p - c;
  double d5 = dot(ab, cp), d6 = dot(ac, cp);
  if (d6 >= 0 && d5 <= d6) return c;
  double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + ac * (d2 / (d2 - d6));
  double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0)
    return b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
  double denom = 1 / (va + vb + vc);
  return a + ab * (vb * denom) + ac * (vc * denom);
}

Box Bvh::bounds() const {
  Box b;
  if (!nodes.empty()) b.min = nodes[0].lo, b.max = nodes[0].hi;
  return b;
}

Bvh build_bvh(const TriMesh& mesh) {
  Bvh bvh;
  if (mesh.triangles.empty()) return bvh;
  std::vector<Bvh::Tri> src(mesh.triangles.size());
  Builder b{src, std::vector<Item>(src.size()), bvh.nodes};
  for (std::size_t i = 0; i < src.size(); ++i) {
    const auto& t = mesh.triangles[i];
    src[i] = {mesh.vertices[t[0]], mesh.vertices[t[1]], mesh.vertices[t[2]]};
    Vec3 c = (src[i].a + src[i].b + src[i].c) / 3.0;
    b.items[i] = {{float(c.x), float(c.y), float(c.z)}, static_cast<std::uint32_t>(i)};
  }
  bvh.nodes.reserve(4 * src.size() / kLeafSize + 2);
  bvh.nodes.push_back({});
  b.build(0, 0, static_cast<std::uint32_t>(src.size()), 0);
  bvh.tris.resize(src.size());
  bvh.ids.resize(src.size());
  for (std::size_t i = 0; i < src.size(); ++i) {
    bvh.ids[i] = b.items[i].id;
    bvh.tris[i] = src[b.items[i].id];
  }
  return bvh;
}

std::vector<double> ray_hits(const Bvh& bvh, Vec3 origin, Vec3 dir) {
  std::vector<double> hits;
  const double inf = std::numeric_limits<double>::infinity();
  walk_ray(bvh, origin, dir, inf, false, [&](double t) { hits.push_back(t); });
  std::sort(hits.begin(), hits.end());
  return hits;
}

std::vector<double> line_hits(const Bvh& bvh, Vec3 origin, Vec3 dir) {
  const double back = 1e4;
  std::vector<double> out;
  for (double x : ray_hits(bvh, origin - back * dir, dir))
    if (out.empty() || std::abs(x - back - out.back()) > 1e-7) out.push_back(x - back);
  return out;
}

std::vector<double> line_hits_beyond(const Bvh& bvh, Vec3 origin, Vec3 dir, bool origin_outside) {
  if (!origin_outside) return line_hits(bvh, origin, dir);
  std::vector<double> out;
  for (double x : ray_hits(bvh, origin, dir))
    if (out.empty() || std::abs(x - out.back()) > 1e-7) out.push_back(x);
  return out;
}

bool clear_around_origin(const Bvh& bvh, double radius) {
  return !is_inside(bvh, {0, 0, 0}) && distance_to_surface(bvh, {0, 0, 0}) > radius;
}

double clearance_at_origin(const Bvh& bvh) {
  return is_inside(bvh, {0, 0, 0}) ? -1 : distance_to_surface(bvh, {0, 0, 0});
}

Bvh near_ray(const Bvh& bvh, Vec3 origin, Vec3 dir, double radius) {
  // A point within radius of the ray lies in a box only if the ray meets the
  // box grown by radius on every side.
  TriMesh near;
  if (bvh.empty()) return {};
  const Vec3 inv{1 / dir.x, 1 / dir.y, 1 / dir.z};
  const Vec3 grow{radius, radius, radius};
  std::array<std::uint32_t, 128> stack{};
  std::size_t top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Bvh::Node& n = bvh.nodes[stack[--top]];
    const Bvh::Node grown{n.lo - grow, n.hi + grow, n.first, n.count};
    if (hit_box(grown, origin, inv, std::numeric_limits<double>::infinity()) ==
        std::numeric_limits<double>::infinity())
      continue;
    if (n.count > 0) {
      for (std::uint32_t i = n.first; i < n.first + n.count; ++i) {
        const auto v = static_cast<std::uint32_t>(near.vertices.size());
        near.vertices.insert(near.vertices.end(), {bvh.tris[i].a, bvh.tris[i].b, bvh.tris[i].c});
        near.triangles.push_back({v, v + 1, v + 2});
      }
      continue;
    }
    stack[top++] = n.first + 1;
    stack[top++] = n.first;
  }
  return build_bvh(near);
}

double first_hit(const Bvh& bvh, Vec3 origin, Vec3 dir) {
  double best = std::numeric_limits<double>::infinity();
  walk_ray(bvh, origin, dir, best, true, [&](double t) { best = std::min(best, t); });
  return best;
}

double enclosure(const Bvh& bvh, Vec3 p, int samples) {
  if (bvh.empty() || samples <= 0) return 0;
  const double golden = std::numbers::pi * (3 - std::sqrt(5.0));
  int hit = 0;
  for (int i = 0; i < samples; ++i) {  // a Fibonacci spiral: even, and the same every run
    const double z = 1 - (2 * i + 1.0) / samples, r = std::sqrt(std::max(0.0, 1 - z * z));
    const Vec3 d{r * std::cos(golden * i), r * std::sin(golden * i), z};
    hit += !ray_hits(bvh, p, d).empty();
  }
  return static_cast<double>(hit) / samples;
}

bool is_inside(const Bvh& bvh, Vec3 p) {
  if (bvh.empty()) return false;
  Box b = bvh.bounds();
  for (int k = 0; k < 3; ++k)
    if (p[k] < b.min[k] || p[k] > b.max[k]) return false;
  // Directions with irrational-looking components rarely line up with the
  // edges of scanned or generated meshes.
  static const std::array<Vec3, 5> dirs = {
      Vec3{0.5773502691896258, 0.5773502691896257, 0.5773502691896259},
      Vec3{-0.2672612419124244, 0.8017837257372732, 0.5345224838248488},
      Vec3{0.7071067811865476, -0.1796053020267749, -0.6837634587578276},
      Vec3{-0.4082482904638631, -0.8164965809277261, 0.4082482904638630},
      Vec3{0.1301889109808991, 0.3450504526313046, -0.9295165178043389}};
  double tol = 1e-9 * (1 + norm(b.size()));
  int in = 0, out = 0;
  for (const Vec3& d : dirs) {
    (odd_crossings(bvh, p, d, tol) ? in : out) += 1;
    if (in >= 3) return true;  // a majority of the five settles it
    if (out >= 3) return false;
  }
  return in > out;
}

Vec3 closest_point(const Bvh& bvh, Vec3 p) {
  Vec3 best_point = p;
  if (bvh.empty()) return best_point;
  double best = std::numeric_limits<double>::infinity();
  std::array<std::uint32_t, 128> stack{};
  std::size_t top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Bvh::Node& n = bvh.nodes[stack[--top]];
    if (box_distance2(n, p) >= best) continue;
    if (n.count > 0) {
      for (std::uint32_t i = n.first; i < n.first + n.count; ++i) {
        const Bvh::Tri& t = bvh.tris[i];
        Vec3 q = closest_on_triangle(p, t.a, t.b, t.c);
        double d = squared_norm(q - p);
        if (d < best) best = d, best_point = q;
      }
    } else {
      // Visit the nearer child first (pushed last) so pruning bites early.
      std::uint32_t l = n.first, r = n.first + 1;
      if (box_distance2(bvh.nodes[l], p) < box_distance2(bvh.nodes[r], p)) std::swap(l, r);
      stack[top++] = l;
      stack[top++] = r;
    }
  }
  return best_point;
}

double distance_to_surface(const Bvh& bvh, Vec3 p) {
  if (bvh.empty()) return std::numeric_limits<double>::infinity();
  return distance(closest_point(bvh, p), p);
}

Vec3 farthest_interior_point(const TriMesh& mesh, const Bvh& bvh) {
  Box box = bounding_box(mesh);
  if (box.empty() || bvh.empty()) return box.empty() ? Vec3{} : box.centre();
  const int grid = 24;
  const double diag = norm(box.size());
  const double tol = 1e-9 * (1 + diag);
  // Interior intervals of axis-parallel lines: exact, and they find thin walls
  // that a point grid would step over.
  std::vector<Vec3> candidates;
  for (int axis = 0; axis < 3; ++axis) {
    int u = (axis + 1) % 3, v = (axis + 2) % 3;
    Vec3 dir;
    dir[axis] = 1;
    for (int i = 0; i < grid; ++i)
      for (int j = 0; j < grid; ++j) {
        Vec3 o;
        // Irrational-looking offsets keep the lines off symmetry axes and edges.
        o[u] = box.min[u] + box.size()[u] * (i + 0.5 + 0.0618034) / grid;
        o[v] = box.min[v] + box.size()[v] * (j + 0.5 + 0.0414214) / grid;
        o[axis] = box.min[axis] - 0.01 * diag - 1;
        auto raw = ray_hits(bvh, o, dir);
        std::vector<double> hits;
        for (double t : raw)
          if (hits.empty() || t - hits.back() > tol) hits.push_back(t);
        if (hits.size() % 2 != 0) continue;  // grazed an edge: parity unknown
        for (std::size_t k = 0; k + 1 < hits.size(); k += 2)
          candidates.push_back(o + dir * (0.5 * (hits[k] + hits[k + 1])));
      }
  }
  struct Scored {
    double d;
    Vec3 p;
  };
  std::vector<Scored> scored;
  for (const Vec3& c : candidates) scored.push_back({distance_to_surface(bvh, c), c});
  std::sort(scored.begin(), scored.end(),
            [](const Scored& a, const Scored& b) { return a.d > b.d; });
  std::vector<Vec3> dirs;
  for (int x = -1; x <= 1; ++x)
    for (int y = -1; y <= 1; ++y)
      for (int z = -1; z <= 1; ++z)
        if (x || y || z) dirs.push_back(normalized(Vec3{double(x), double(y), double(z)}));
  Scored best{-1, box.centre()};
  const std::size_t starts = std::min<std::size_t>(scored.size(), 6);
  for (std::size_t s = 0; s < starts; ++s) {
    if (!is_inside(bvh, scored[s].p)) continue;
    Scored cur = scored[s];
    double step = std::max(cur.d, diag / grid) * 0.5;
    for (int iter = 0; iter < 400 && step > 1e-4 * diag; ++iter) {
      Scored next = cur;
      for (const Vec3& d : dirs) {
        Vec3 q = cur.p + d * step;
        double dq = distance_to_surface(bvh, q);
        if (dq > next.d && is_inside(bvh, q)) next = {dq, q};
      }
      if (next.d > cur.d)
        cur = next;
      else
        step *= 0.5;
    }
    if (cur.d > best.d) best = cur;
  }
  return best.p;
}

double segment_distance(const Vec3& p, const Vec3& q, const Vec3& r, const Vec3& s) {
  const Vec3 d1 = q - p, d2 = s - r, w = p - r;
  const double a = dot(d1, d1), e = dot(d2, d2), f = dot(d2, w);
  double t1 = 0, t2 = 0;
  if (a <= 1e-30 && e <= 1e-30) return distance(p, r);
  if (a <= 1e-30) {
    t2 = std::clamp(f / e, 0.0, 1.0);
  } else {
    const double c = dot(d1, w);
    if (e <= 1e-30) {
      t1 = std::clamp(-c / a, 0.0, 1.0);
    } else {
      const double b = dot(d1, d2), den = a * e - b * b;
      t1 = den > 0 ? std::clamp((b * f - c * e) / den, 0.0, 1.0) : 0.0;
      t2 = (b * t1 + f) / e;
      if (t2 < 0) {
        t2 = 0;
        t1 = std::clamp(-c / a, 0.0, 1.0);
      } else if (t2 > 1) {
        t2 = 1;
        t1 = std::clamp((b - c) / a, 0.0, 1.0);
      }
    }
  }
  return distance(p + d1 * t1, r + d2 * t2);
}

}  // namespace sherd
