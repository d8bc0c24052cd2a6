#include "sherd/mesh/clip.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <unordered_map>

#include "sherd/base/errors.h"

namespace sherd {
namespace {

// --- the flat cap: ear clipping of polygons with holes ------------------------
//
// Every clip replaces the polygon edges a->b->c by a->c and emits (a, b, c),
// so the triangles always cover each loop edge exactly once in reverse, and
// the cap closes the mesh whatever rounding does to the geometry. Holes are
// joined to their outer loop by a bridge (two copies of each end vertex).

struct Node {
  std::uint32_t id;  // mesh vertex index
  double x, y;
  int prev = -1, next = -1;
};

double area2(const Node& a, const Node& b, const Node& c) {
  return (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
}

double squared_norm2(const Node& a, const Node& b) {
  return (b.x - a.x) * (b.x - a.x) + (b.y - a.y) * (b.y - a.y);
}

bool in_triangle(const Node& a, const Node& b, const Node& c, const Node& p) {
  return area2(a, b, p) >= 0 && area2(b, c, p) >= 0 && area2(c, a, p) >= 0;
}

double loop_area(const std::vector<Node>& pts) {
  double s = 0;
  for (size_t i = 0, j = pts.size() - 1; i < pts.size(); j = i++)
    s += pts[j].x * pts[i].y - pts[i].x * pts[j].y;
  return s / 2;
}

bool inside_loop(const std::vector<Node>& loop, double x, double y) {
  bool in = false;
  for (size_t i = 0, j = loop.size() - 1; i < loop.size(); j = i++) {
    const Node &a = loop[i], &b = loop[j];
    if ((a.y > y) != (b.y > y) && x < a.x + (y - a.y) * (b.x - a.x) / (b.y - a.y)) in = !in;
  }
  return in;
}

class Cap {
 public:
  Cap(std::vector<std::array<std::uint32_t, 3>>& out, ClipStats* stats)
      : out_(out), stats_(stats) {}

  // Triangulates outer (counter-clockwise) with holes (clockwise).
  void fill(const std::vector<Node>& outer, std::vector<const std::vector<Node>*> holes) {
    nodes_.clear();
    int start = link(outer);
    std::sort(holes.begin(), holes.end(), [](auto* a, auto* b) { return max_x(*a) > max_x(*b); });
    for (auto* h : holes) start = join_hole(start, link(*h));
    clip(start);
  }

 private:
  static double max_x(const std::vector<Node>& l) {
    double m = -HUGE_VAL;
    for (const auto& n : l) m = std::max(m, n.x);
    return m;
  }

  int link(const std::vector<Node>& loop) {
    int first = static_cast<int>(nodes_.size());
    for (size_t i = 0; i < loop.size(); ++i) {
      Node n = loop[i];
      n.prev = first + static_cast<int>((i + loop.size() - 1) % loop.size());
      n.next = first + static_cast<int>((i + 1) % loop.size());
      nodes_.push_back(n);
    }
    return first;
  }

  int copy(int i) {
    nodes_.push_back(nodes_[static_cast<size_t>(i)]);
    return static_cast<int>(nodes_.size()) - 1;
  }

  Node& at(int i) { return nodes_[static_cast<size_t>(i)]; }

  // Joins the hole loop (any node h0) to the polygon through start; returns a node of the result.
  int join_hole(int start, int h0) {
    int m = h0;
    for (int p = at(h0).next; p != h0; p = at(p).next)
      if (at(p).x > at(m).x || (at(p).x == at(m).x && at(p).y < at(m).y)) m = p;
    const double hx = at(m).x, hy = at(m).y;
    // Nearest polygon edge crossed by the ray from m towards +x.
    int best = -1;
    double qx = HUGE_VAL;
    int p = start;
    do {
      const Node &a = at(p), &b = at(a.next);
      if ((a.y <= hy && b.y >= hy) || (b.y <= hy && a.y >= hy)) {
        double x = a.y == b.y ? std::min(a.x, b.x) : a.x + (hy - a.y) * (b.x - a.x) / (b.y - a.y);
        if (x >= hx && x < qx) {
          qx = x;
          best = a.x > b.x ? p : a.next;
        }
      }
      p = at(p).next;
    } while (p != start);
    if (best < 0) best = start;  // rounding put the hole outside: any bridge keeps the cap closed
    // A polygon vertex inside the triangle (m, hit, best) would block the bridge:
    // take the one closest in angle to the ray instead.
    Node mn = at(m), hit = at(m);
    hit.x = qx == HUGE_VAL ? at(best).x : qx;
    int bridge = best;
    double best_tan = HUGE_VAL;
    p = start;
    do {
      const Node& c = at(p);
      if (p != best && c.x >= hx) {
        const Node& b = at(best);
        bool inside = hy < b.y ? in_triangle(mn, hit, b, c) : in_triangle(mn, b, hit, c);
        if (inside && c.x > hx) {
          double t = std::abs(hy - c.y) / (c.x - hx);
          if (t < best_tan) {
            best_tan = t;
            bridge = p;
          }
        }
      }
      p = at(p).next;
    } while (p != start);
    // bridge -> m -> ... hole ... -> m2 -> bridge2 -> (old bridge.next)
    int m2 = copy(m), b2 = copy(bridge);
    int bn = at(bridge).next, mp = at(m).prev;
    at(bridge).next = m;
    at(m).prev = bridge;
    at(b2).next = bn;
    at(bn).prev = b2;
    at(m2).next = b2;
    at(b2).prev = m2;
    at(mp).next = m2;
    at(m2).prev = mp;
    return bridge;
  }

  void remove(int i) {
    at(at(i).prev).next = at(i).next;
    at(at(i).next).prev = at(i).prev;
  }

  // Only reflex (or flat) vertices can block an ear; they sit in a uniform
  // grid over the loop, so an ear test looks at the few near the ear instead
  // of walking the whole loop. The flags follow every relinking, so the
  // answers (and the triangles) are the same as a walk's.
  bool reflex(int i) { return area2(at(at(i).prev), at(i), at(at(i).next)) <= 0; }
  int cell(double v, double v0) const {
    return std::clamp(static_cast<int>((v - v0) * inv_cell_), 0, grid_ - 1);
  }
  void index(int i) {
    cells_[static_cast<size_t>(cell(at(i).y, y0_) * grid_ + cell(at(i).x, x0_))].push_back(i);
  }
  void update(int i) {
    const bool r = reflex(i);
    if (r && !reflex_[static_cast<size_t>(i)]) index(i);
    reflex_[static_cast<size_t>(i)] = r;
  }

  void build_grid(int start, int count) {
    double x1 = -HUGE_VAL, y1 = -HUGE_VAL;
    x0_ = y0_ = HUGE_VAL;
    int p = start;
    do {
      x0_ = std::min(x0_, at(p).x), x1 = std::max(x1, at(p).x);
      y0_ = std::min(y0_, at(p).y), y1 = std::max(y1, at(p).y);
      p = at(p).next;
    } while (p != start);
    grid_ = std::max(1, static_cast<int>(std::sqrt(static_cast<double>(count))));
    const double extent = std::max(x1 - x0_, y1 - y0_);
    inv_cell_ = extent > 0 ? grid_ / extent : 0;
    cells_.assign(static_cast<size_t>(grid_) * static_cast<size_t>(grid_), {});
    reflex_.assign(nodes_.size(), 0);
    gone_.assign(nodes_.size(), 0);
    p = start;
    do {
      if ((reflex_[static_cast<size_t>(p)] = reflex(p))) index(p);
      p = at(p).next;
    } while (p != start);
  }

  // The whole loop, for a flat or nearly flat ear: its three tests pass, in
  // floating point, anywhere near its line, also far outside its box.
  bool blocked_walking(const Node& a, const Node& b, const Node& c) {
    for (int p = c.next; p != b.prev; p = at(p).next) {
      const Node& q = at(p);
      if (q.id == a.id || q.id == b.id || q.id == c.id) continue;
      if (area2(at(q.prev), q, at(q.next)) > 0) continue;  // convex points never block alone
      if (in_triangle(a, b, c, q)) return true;
    }
    return false;
  }

  bool is_ear(int e, bool strict) {
    const int ia = at(e).prev, ic = at(e).next;
    const Node &a = at(ia), &b = at(e), &c = at(ic);
    double ar = area2(a, b, c);
    if (strict ? ar <= 0 : ar < 0) return false;
    const double longest =
        std::max({squared_norm2(a, b), squared_norm2(b, c), squared_norm2(c, a)});
    if (ar <= 1e-6 * longest) return !blocked_walking(a, b, c);  // some angle's sine under 1e-6
    // The ear's box, a rounding's width larger on every side.
    const double eps = 1e-9 * (1 + std::abs(a.x) + std::abs(a.y));
    const int cx0 = cell(std::min({a.x, b.x, c.x}) - eps, x0_),
              cx1 = cell(std::max({a.x, b.x, c.x}) + eps, x0_);
    const int cy0 = cell(std::min({a.y, b.y, c.y}) - eps, y0_),
              cy1 = cell(std::max({a.y, b.y, c.y}) + eps, y0_);
    for (int cy = cy0; cy <= cy1; ++cy)
      for (int cx = cx0; cx <= cx1; ++cx)
        for (int p : cells_[static_cast<size_t>(cy * grid_ + cx)]) {
          if (gone_[static_cast<size_t>(p)] || !reflex_[static_cast<size_t>(p)] || p == ia ||
              p == e || p == ic)
            continue;
          const Node& q = at(p);
          if (q.id == a.id || q.id == b.id || q.id == c.id) continue;
          if (in_triangle(a, b, c, q)) return false;
        }
    return true;
  }

  void emit(int e) {
    std::uint32_t a = at(at(e).prev).id, b = at(e).id, c = at(at(e).next).id;
    if (a != b && b != c && c != a) out_.push_back({a, b, c});
  }

  void clip(int ear) {
    int count = 1;
    for (int p = at(ear).next; p != ear; p = at(p).next) ++count;
    build_grid(ear, count);
    int stop = ear, pass = 0;
    while (count > 3) {
      if (pass == 2 || is_ear(ear, pass == 0)) {
        if (pass == 2 && stats_) ++stats_->forced_ears;
        emit(ear);
        int next = at(ear).next;
        remove(ear);
        gone_[static_cast<size_t>(ear)] = 1;
        --count;
        // A bridge's two copies meeting leave a zero-length edge: drop it.
        if (count > 3 && at(at(next).prev).id == at(next).id) {
          int dup = at(next).prev;
          remove(dup);
          gone_[static_cast<size_t>(dup)] = 1;
          --count;
        }
        update(at(next).prev);
        update(next);
        ear = stop = next;
        pass = 0;
        continue;
      }
      ear = at(ear).next;
      if (ear == stop) ++pass;
    }
    if (count == 3) emit(ear);
  }

  std::vector<char> reflex_, gone_;
  std::vector<std::vector<int>> cells_;
  double x0_ = 0, y0_ = 0, inv_cell_ = 0;
  int grid_ = 1;

  std::vector<std::array<std::uint32_t, 3>>& out_;
  ClipStats* stats_;
  std::vector<Node> nodes_;
};

std::uint64_t edge_key(std::uint32_t a, std::uint32_t b) {
  return a < b ? (std::uint64_t(a) << 32) | b : (std::uint64_t(b) << 32) | a;
}

Vec3 as_float(const Vec3& v) {
  return {static_cast<float>(v.x), static_cast<float>(v.y), static_cast<float>(v.z)};
}

}  // namespace

TriMesh clip_closed(const TriMesh& mesh, HalfSpace keep, double clearance_mm, ClipStats* stats) {
  const Vec3 n = normalized(keep.normal);
  double d = keep.offset;
  std::vector<double> s(mesh.vertices.size());
  for (int attempt = 0;; ++attempt) {
    bool clear = true;
    for (size_t i = 0; i < s.size(); ++i) {
      s[i] = dot(n, mesh.vertices[i]) - d;
      if (std::abs(s[i]) < clearance_mm) clear = false;
    }
    if (clear || attempt == 50) break;
    d -= clearance_mm * (1.37 + 0.61 * attempt);  // grow the kept side a little, off the vertices
  }
  if (stats) stats->offset_used = d;
  TriMesh out;
  std::vector<std::uint32_t> remap(mesh.vertices.size(), UINT32_MAX);
  auto kept = [&](std::uint32_t v) {
    if (remap[v] == UINT32_MAX) {
      remap[v] = static_cast<std::uint32_t>(out.vertices.size());
      out.vertices.push_back(mesh.vertices[v]);
    }
    return remap[v];
  };
  std::unordered_map<std::uint64_t, std::uint32_t> cuts;
  auto cut = [&](std::uint32_t a, std::uint32_t b) {
    auto [it, added] = cuts.try_emplace(edge_key(a, b), 0);
    if (added) {
      std::uint32_t lo = std::min(a, b), hi = std::max(a, b);
      double t = s[lo] / (s[lo] - s[hi]);
      it->second = static_cast<std::uint32_t>(out.vertices.size());
      out.vertices.push_back(
          as_float(mesh.vertices[lo] + t * (mesh.vertices[hi] - mesh.vertices[lo])));
    }
    return it->second;
  };
  std::unordered_map<std::uint32_t, std::uint32_t> cap_next;  // reversed boundary edges: to -> from
  auto boundary = [&](std::uint32_t from, std::uint32_t to) {
    if (!cap_next.emplace(to, from).second)
      throw GeometryError("chunk cut: the shell is not a closed manifold along a cut plane");
  };
  for (const auto& t : mesh.triangles) {
    int mask = (s[t[0]] > 0) | (s[t[1]] > 0) << 1 | (s[t[2]] > 0) << 2;
    if (mask == 0) continue;
    if (mask == 7) {
      out.triangles.push_back({kept(t[0]), kept(t[1]), kept(t[2])});
      continue;
    }
    int count = __builtin_popcount(static_cast<unsigned>(mask));
    for (int k = 0; k < 3; ++k) {
      std::uint32_t p = t[k], q = t[(k + 1) % 3], r = t[(k + 2) % 3];
      if (count == 1 && s[p] > 0) {
        std::uint32_t cpq = cut(p, q), crp = cut(r, p);
        out.triangles.push_back({kept(p), cpq, crp});
        boundary(cpq, crp);
        break;
      }
      if (count == 2 && s[r] <= 0) {
        std::uint32_t cqr = cut(q, r), crp = cut(r, p);
        std::uint32_t kp = kept(p), kq = kept(q);
        out.triangles.push_back({kp, kq, cqr});
        out.triangles.push_back({kp, cqr, crp});
        boundary(cqr, crp);
        break;
      }
    }
  }
  if (cap_next.empty()) return out;
  // Cap loops, projected on the plane seen from outside the kept part (along -n).
  const Vec3 w = -n;
  const auto [u, v] = disc_frame(w);
  std::vector<std::vector<Node>> loops;
  std::unordered_map<std::uint32_t, bool> used;
  for (const auto& [first, _] : cap_next) {
    if (used[first]) continue;
    std::vector<Node> loop;
    std::uint32_t at = first;
    do {
      used[at] = true;
      const Vec3& p = out.vertices[at];
      loop.push_back({at, dot(p, u), dot(p, v)});
      auto it = cap_next.find(at);
      if (it == cap_next.end())
        throw GeometryError("chunk cut: a cut curve does not close (the shell has a boundary)");
      at = it->second;
    } while (at != first && loop.size() <= cap_next.size());
    if (at != first) throw GeometryError("chunk cut: a cut curve does not close");
    loops.push_back(std::move(loop));
  }
  if (stats) stats->cap_loops += loops.size();
  std::vector<double> areas;
  for (const auto& l : loops) areas.push_back(loop_area(l));
  std::vector<std::vector<const std::vector<Node>*>> holes(loops.size());
  std::vector<bool> fill(loops.size(), false);
  for (size_t h = 0; h < loops.size(); ++h) {
    if (areas[h] >= 0) {
      fill[h] = true;
      continue;
    }
    size_t owner = SIZE_MAX;
    for (size_t o = 0; o < loops.size(); ++o)
      if (areas[o] > 0 && inside_loop(loops[o], loops[h][0].x, loops[h][0].y) &&
          (owner == SIZE_MAX || areas[o] < areas[owner]))
        owner = o;
    if (owner != SIZE_MAX) {
      holes[owner].push_back(&loops[h]);
    } else if (-areas[h] < 1e-6) {
      fill[h] = true;  // a speck that rounding turned over: close it on its own
    } else {
      throw GeometryError(
          "chunk cut: a cut curve runs the wrong way round (inconsistent orientation)");
    }
  }
  Cap cap(out.triangles, stats);
  for (size_t o = 0; o < loops.size(); ++o)
    if (fill[o]) cap.fill(loops[o], holes[o]);
  return out;
}

}  // namespace sherd
