#include "sherd/fracture/spherical_polygon.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>

#include "sherd/fracture/sphere.h"

namespace sherd {
namespace {

constexpr double kPi = std::numbers::pi;

// Edges of a closed outline or open chain with their great-circle normals,
// grouped in runs of consecutive edges bounded by spherical caps, so that
// edge pairs are only tested where the caps overlap.
class EdgeSet {
 public:
  EdgeSet(const std::vector<Vec3>& v, bool closed)
      : v_(v), n_(static_cast<int>(v.size())), edges_(closed ? n_ : n_ - 1) {
    normals_.reserve(edges_);
    for (int i = 0; i < edges_; ++i) normals_.push_back(normalized(cross(start(i), end(i))));
    for (int first = 0; first < edges_; first += kRun) {
      const int last = std::min(first + kRun, edges_);
      Vec3 sum{};
      for (int i = first; i <= last; ++i) sum += v_[i % n_];
      const Vec3 c = normalized(sum);
      double lowest = 1;
      for (int i = first; i <= last; ++i) lowest = std::min(lowest, dot(c, v_[i % n_]));
      // A cap under a hemisphere is convex, so it holds the arcs too.
      const double r = lowest > 0.02 ? std::acos(lowest) + 1e-9 : kPi;
      runs_.push_back({first, last, c, r, std::cos(r), std::sin(r)});
    }
  }
  const Vec3& start(int i) const { return v_[i]; }
  const Vec3& end(int i) const { return v_[(i + 1) % n_]; }
  const Vec3& normal(int i) const { return normals_[i]; }
  int size() const { return edges_; }

  //! Calls fn(i, j) for edge i of this set and edge j of other whose runs'
  //! caps overlap, until fn returns false.
  template <class Fn>
  void for_each_candidate_pair(const EdgeSet& other, Fn&& fn, bool upper_only = false) const {
    for (std::size_t a = 0; a < runs_.size(); ++a)
      for (std::size_t b = upper_only ? a : 0; b < other.runs_.size(); ++b) {
        const Run& ra = runs_[a];
        const Run& rb = other.runs_[b];
        // Caps apart: the angle between centres exceeds the sum of radii.
        if (ra.radius + rb.radius < kPi &&
            dot(ra.centre, rb.centre) < ra.cos_r * rb.cos_r - ra.sin_r * rb.sin_r)
          continue;
        for (int i = ra.first; i < ra.last; ++i)
          for (int j = rb.first; j < rb.last; ++j)
            if (!fn(i, j)) return;
      }
  }

 private:
  static constexpr int kRun = 16;
  struct Run {
    int first, last;  // edges [first, last)
    Vec3 centre;
    double radius, cos_r, sin_r;
  };
  const std::vector<Vec3>& v_;
  int n_, edges_;
  std::vector<Vec3> normals_;
  std::vector<Run> runs_;
};

// Unit normal of the great circle through a and b (left side positive).
Vec3 unit_normal(const Vec3& a, const Vec3& b) { return normalized(cross(a, b)); }

// An endpoint within tol of the other arc's great circle: a contact if it is
// also near that arc, otherwise the arcs cannot meet (a minor arc meets a great
// circle at most once).
bool near_contact(double s, const Vec3& p, const Vec3& a, const Vec3& b, double tol) {
  return std::abs(s) <= tol && distance_to_arc(p, a, b) <= tol;
}

// Open or closed sequence of vertices joined by great arcs, as an EdgeSet over
// the vertices 0..count-1 (closed: count edges, open: count-1 edges).
bool chain_is_simple(const std::vector<Vec3>& v, bool closed, const SphericalTolerance& tol) {
  const int n = static_cast<int>(v.size());
  const int edges = closed ? n : n - 1;
  if (edges < 1) return false;
  for (int i = 0; i < edges; ++i) {
    const Vec3& a = v[i];
    const Vec3& b = v[(i + 1) % n];
    // Chord and arc agree to far below tol.vertex at that length.
    if (squared_norm(a - b) < tol.vertex * tol.vertex) return false;
    if (dot(a, b) < 0 && norm(cross(a, b)) < tol.orientation) return false;  // spans pi
  }
  // Consecutive edges must not fold back onto each other: the next vertex
  // near the great circle of an edge, on its way back.
  for (int i = 0; i + 1 < edges || (closed && i < edges); ++i) {
    const Vec3& a = v[i];
    const Vec3& b = v[(i + 1) % n];
    const Vec3& c = v[(i + 2) % n];
    const Vec3 nab = normalized(cross(a, b)), nbc = normalized(cross(b, c));
    if (std::abs(dot(nab, c)) < tol.vertex && dot(cross(b, c), nab) <= 0) return false;
    if (std::abs(dot(nbc, a)) < tol.vertex && dot(cross(b, a), nbc) >= 0) return false;
  }
  if (closed && n == 3) return true;
  EdgeSet set(v, closed);
  bool simple = true;
  set.for_each_candidate_pair(
      set,
      [&](int i, int j) {
        if (j <= i) return true;
        const bool adjacent = j == i + 1 || (closed && i == 0 && j == edges - 1);
        if (adjacent) return true;
        const double e = 2 * std::max(tol.orientation, tol.vertex);
        const double sc = dot(set.normal(i), set.start(j)), sd = dot(set.normal(i), set.end(j));
        if ((sc > e && sd > e) || (sc < -e && sd < -e)) return true;
        if (arcs_cross(set.start(i), set.end(i), set.start(j), set.end(j), tol) !=
            ArcCrossing::kNone) {
          simple = false;
          return false;
        }
        return true;
      },
      true);
  return simple;
}

struct Ball {
  Vec3 centre;
  double radius2 = -1;  // squared radius; negative: empty
  bool holds(const Vec3& p) const {
    return squared_norm(p - centre) <= radius2 * (1 + 1e-12) + 1e-18;
  }
};

// The ball with all of the (up to 4) support points on its boundary.
Ball ball_through(const Vec3* s, int count) {
  Ball b;
  if (count == 0) return b;
  const Vec3& a = s[0];
  if (count == 1) return {a, 0};
  const Vec3 ab = s[1] - a;
  if (count == 2) return {a + ab * 0.5, 0.25 * squared_norm(ab)};
  const Vec3 ac = s[2] - a;
  const Vec3 n = cross(ab, ac);
  const double n2 = squared_norm(n);
  if (count == 3) {
    if (n2 <= 0) return ball_through(s, 2);
    const Vec3 o = (cross(n, ab) * squared_norm(ac) + cross(ac, n) * squared_norm(ab)) / (2 * n2);
    return {a + o, squared_norm(o)};
  }
  const Vec3 ad = s[3] - a;
  const double det = dot(ab, cross(ac, ad));
  if (std::abs(det) <= 1e-18) return ball_through(s, 3);
  const Vec3 o = (cross(ac, ad) * squared_norm(ab) + cross(ad, ab) * squared_norm(ac) +
                  cross(ab, ac) * squared_norm(ad)) /
                 (2 * det);
  return {a + o, squared_norm(o)};
}

// Welzl's algorithm over points[0, n) with the given support set.
Ball welzl(const std::vector<Vec3>& points, std::size_t n, Vec3* support, int count) {
  Ball b = ball_through(support, count);
  if (count == 4) return b;
  for (std::size_t i = 0; i < n; ++i) {
    if (b.holds(points[i])) continue;
    support[count] = points[i];
    b = welzl(points, i, support, count + 1);
  }
  return b;
}

// Smallest ball around the points, in a fixed scrambled order (expected
// linear time; deterministic).
Ball smallest_ball(const std::vector<Vec3>& points) {
  std::vector<Vec3> order(points);
  std::uint64_t state = 0x9E3779B97F4A7C15ull;
  for (std::size_t i = order.size(); i > 1; --i) {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    std::swap(order[i - 1], order[(state >> 33) % i]);
  }
  Vec3 support[4];
  return welzl(order, order.size(), support, 0);
}

struct Crossing {
  int pe = 0;     // polygon edge
  double pt = 0;  // arc length along the polygon edge
  int ce = 0;     // curve edge
  double ct = 0;  // arc length along the curve edge
  Vec3 x;
  bool entering = false;  // the curve enters the polygon's region here
};

// All transversal crossings of the two closed outlines, or nothing if any
// pair of edges is degenerate.
std::optional<std::vector<Crossing>> find_crossings(const std::vector<Vec3>& polygon,
                                                    const std::vector<Vec3>& curve,
                                                    const SphericalTolerance& tol) {
  EdgeSet p(polygon, true), c(curve, true);
  std::vector<Crossing> out;
  bool degenerate = false;
  const double e = 2 * std::max(tol.orientation, tol.vertex);
  p.for_each_candidate_pair(c, [&](int i, int j) {
    // Cheap rejection with the stored normals: one arc wholly on one side.
    const double sc = dot(p.normal(i), c.start(j)), sd = dot(p.normal(i), c.end(j));
    if ((sc > e && sd > e) || (sc < -e && sd < -e)) return true;
    const double sa = dot(c.normal(j), p.start(i)), sb = dot(c.normal(j), p.end(i));
    if ((sa > e && sb > e) || (sa < -e && sb < -e)) return true;
    const ArcCrossing k = arcs_cross(p.start(i), p.end(i), c.start(j), c.end(j), tol);
    if (k == ArcCrossing::kDegenerate) {
      degenerate = true;
      return false;
    }
    if (k == ArcCrossing::kCross) {
      Crossing x;
      x.pe = i;
      x.ce = j;
      x.x = arc_crossing_point(p.start(i), p.end(i), c.start(j), c.end(j));
      x.pt = arc_length(p.start(i), x.x);
      x.ct = arc_length(c.start(j), x.x);
      x.entering = dot(p.normal(i), c.end(j)) > 0;
      out.push_back(x);
    }
    return true;
  });
  if (degenerate) return std::nullopt;
  return out;
}

// Vertices of a closed loop strictly between position (e1, t1) and the next
// position (e2, t2), going forward.
void append_forward(const std::vector<Vec3>& v, int e1, double t1, int e2, double t2,
                    std::vector<Vec3>& out) {
  const int n = static_cast<int>(v.size());
  if (e1 == e2 && t2 > t1) return;
  for (int i = (e1 + 1) % n;; i = (i + 1) % n) {
    out.push_back(v[i]);
    if (i == e2) break;
  }
}

// The same going backward from (e1, t1) to the previous position (e2, t2).
void append_backward(const std::vector<Vec3>& v, int e1, double t1, int e2, double t2,
                     std::vector<Vec3>& out) {
  const int n = static_cast<int>(v.size());
  if (e1 == e2 && t2 < t1) return;
  for (int i = e1;; i = (i - 1 + n) % n) {
    out.push_back(v[i]);
    if (i == (e2 + 1) % n) break;
  }
}

// Greiner-Hormann walk over transversal crossings: chords of the curve inside
// the polygon joined by arcs of the polygon's boundary. Nothing if the
// crossings do not alternate as they must (inconsistent predicates).
std::optional<std::vector<std::vector<Vec3>>> walk(const std::vector<Vec3>& polygon,
                                                   const std::vector<Vec3>& curve,
                                                   const std::vector<Crossing>& xs,
                                                   CurveSide side) {
  const int k = static_cast<int>(xs.size());
  std::vector<int> by_p(k), by_c(k), pos_p(k), pos_c(k);
  for (int i = 0; i < k; ++i) by_p[i] = by_c[i] = i;
  std::sort(by_p.begin(), by_p.end(), [&](int a, int b) {
    return xs[a].pe != xs[b].pe ? xs[a].pe < xs[b].pe : xs[a].pt < xs[b].pt;
  });
  std::sort(by_c.begin(), by_c.end(), [&](int a, int b) {
    return xs[a].ce != xs[b].ce ? xs[a].ce < xs[b].ce : xs[a].ct < xs[b].ct;
  });
  for (int i = 0; i < k; ++i) pos_p[by_p[i]] = i, pos_c[by_c[i]] = i;
  const bool inside = side == CurveSide::kInside;
  std::vector<char> used(k, 0);
  std::vector<std::vector<Vec3>> pieces;
  for (int start = 0; start < k; ++start) {
    if (used[start] || xs[start].entering != inside) continue;
    std::vector<Vec3> piece;
    int a = start;
    for (int guard = 0; guard <= k; ++guard) {
      if (used[a] || xs[a].entering != inside) return std::nullopt;
      used[a] = 1;
      piece.push_back(xs[a].x);
      const int b = inside ? by_c[(pos_c[a] + 1) % k] : by_c[(pos_c[a] - 1 + k) % k];
      if (used[b] || xs[b].entering == inside) return std::nullopt;
      used[b] = 1;
      if (inside)
        append_forward(curve, xs[a].ce, xs[a].ct, xs[b].ce, xs[b].ct, piece);
      else
        append_backward(curve, xs[a].ce, xs[a].ct, xs[b].ce, xs[b].ct, piece);
      piece.push_back(xs[b].x);
      const int next = by_p[(pos_p[b] + 1) % k];
      append_forward(polygon, xs[b].pe, xs[b].pt, xs[next].pe, xs[next].pt, piece);
      if (next == start) break;
      a = next;
    }
    if (piece.size() < 3) return std::nullopt;
    pieces.push_back(std::move(piece));
  }
  if (std::count(used.begin(), used.end(), 1) != k) return std::nullopt;
  return pieces;
}

}  // namespace

ArcCrossing arcs_cross(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d,
                       const SphericalTolerance& tol) {
  const Vec3 nab = cross(a, b), ncd = cross(c, d);
  const double lab = norm(nab), lcd = norm(ncd);
  if (lab < tol.orientation || lcd < tol.orientation) return ArcCrossing::kDegenerate;
  const Vec3 uab = nab / lab, ucd = ncd / lcd;
  const double sc = dot(uab, c), sd = dot(uab, d), sa = dot(ucd, a), sb = dot(ucd, b);
  const double e = std::max(tol.orientation, tol.vertex);
  // Both endpoints clearly on one side of the other's great circle.
  if ((sc > e && sd > e) || (sc < -e && sd < -e)) return ArcCrossing::kNone;
  if ((sa > e && sb > e) || (sa < -e && sb < -e)) return ArcCrossing::kNone;
  if (near_contact(sc, c, a, b, tol.vertex) || near_contact(sd, d, a, b, tol.vertex) ||
      near_contact(sa, a, c, d, tol.vertex) || near_contact(sb, b, c, d, tol.vertex))
    return ArcCrossing::kDegenerate;
  // An endpoint on the other great circle but far from the other arc: no contact.
  if (std::abs(sc) <= e || std::abs(sd) <= e || std::abs(sa) <= e || std::abs(sb) <= e)
    return ArcCrossing::kNone;
  // Straddling both ways: a crossing unless it is at the antipode (S2's rule).
  if ((sc > 0) == (sd > 0) || (sa > 0) == (sb > 0)) return ArcCrossing::kNone;
  if ((sd > 0) != (sa > 0)) return ArcCrossing::kNone;
  if (norm(cross(uab, ucd)) < tol.crossing_sine) return ArcCrossing::kDegenerate;
  const Vec3 x = arc_crossing_point(a, b, c, d);
  if (arc_length(x, a) < tol.vertex || arc_length(x, b) < tol.vertex ||
      arc_length(x, c) < tol.vertex || arc_length(x, d) < tol.vertex)
    return ArcCrossing::kDegenerate;
  return ArcCrossing::kCross;
}

Vec3 arc_crossing_point(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  Vec3 x = normalized(cross(unit_normal(a, b), unit_normal(c, d)));
  if (dot(x, a + b) < 0) x = -x;
  return x;
}

double distance_to_arc(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 n = unit_normal(a, b);
  const Vec3 q = p - n * dot(n, p);  // p projected onto the great circle
  if (norm(q) > 0 && dot(cross(a, q), n) >= 0 && dot(cross(q, b), n) >= 0)
    return std::atan2(std::abs(dot(n, p)), norm(q));
  return std::min(arc_length(p, a), arc_length(p, b));
}

bool is_simple(const std::vector<Vec3>& outline, const SphericalTolerance& tol) {
  if (outline.size() < 3) return false;
  return chain_is_simple(outline, true, tol);
}

double spherical_elongation(const std::vector<Vec3>& outline, std::size_t max_samples) {
  if (outline.size() < 3 || max_samples < 2) return 0;
  const double area = spherical_polygon_area(outline);
  const double cap = 2 * std::acos(std::clamp(1 - area / (2 * kPi), -1.0, 1.0));
  const std::size_t stride = (outline.size() + max_samples - 1) / max_samples;
  double least = 1;  // the least cosine: the largest arc
  for (std::size_t i = 0; i < outline.size(); i += stride)
    for (std::size_t j = i + stride; j < outline.size(); j += stride)
      least = std::min(least, dot(outline[i], outline[j]));
  return cap > 0 ? std::acos(std::clamp(least, -1.0, 1.0)) / cap : 0;
}

double signed_area(const std::vector<Vec3>& outline) {
  const double a = spherical_polygon_area(outline);
  return a <= 2 * kPi ? a : a - 4 * kPi;
}

bool is_counter_clockwise(const std::vector<Vec3>& outline) { return signed_area(outline) > 0; }

std::vector<Vec3> reversed(std::vector<Vec3> outline) {
  std::reverse(outline.begin(), outline.end());
  return outline;
}

std::vector<Vec3> remove_near_duplicates(const std::vector<Vec3>& outline, double tol) {
  std::vector<Vec3> out;
  for (const Vec3& v : outline)
    if (out.empty() || arc_length(out.back(), v) >= tol) out.push_back(v);
  while (out.size() > 1 && arc_length(out.back(), out.front()) < tol) out.pop_back();
  return out;
}

std::optional<Vec3> hemisphere_centre(const std::vector<Vec3>& outline, double margin) {
  return hemisphere_centre(outline, margin, spherical_polygon_area(outline));
}

std::optional<Vec3> hemisphere_centre(const std::vector<Vec3>& outline, double margin,
                                      double area) {
  if (outline.size() < 3 || area >= 2 * kPi) return std::nullopt;
  // The smallest ball around points of the unit sphere has radius below 1
  // exactly when they fit an open hemisphere, and its centre's direction is
  // then the centre of the smallest cap around them.
  const Ball b = smallest_ball(outline);
  if (!(b.radius2 < 1) || norm(b.centre) <= 0) return std::nullopt;
  const Vec3 u = normalized(b.centre);
  for (const Vec3& v : outline)
    if (dot(u, v) < margin) return std::nullopt;
  return u;
}

ClipResult clip_to_curve(const std::vector<Vec3>& polygon, const std::vector<Vec3>& curve,
                         CurveSide side, const SphericalTolerance& tol) {
  ClipResult result;
  const auto xs = find_crossings(polygon, curve, tol);
  if (!xs || polygon.size() < 3 || curve.size() < 3) {
    result.status = ClipResult::Status::kDegenerate;
    return result;
  }
  result.crossings = static_cast<int>(xs->size());
  if (xs->empty()) {
    const bool curve_in_polygon = polygon_contains(polygon, curve.front());
    const bool polygon_on_side =
        polygon_contains(curve, polygon.front()) == (side == CurveSide::kInside);
    if (curve_in_polygon && polygon_on_side)
      result.status = ClipResult::Status::kHole;
    else if (curve_in_polygon)
      result.pieces.push_back(side == CurveSide::kInside ? curve : reversed(curve));
    else if (polygon_on_side)
      result.pieces.push_back(polygon);
    return result;
  }
  auto pieces = walk(polygon, curve, *xs, side);
  if (!pieces)
    result.status = ClipResult::Status::kDegenerate;
  else
    result.pieces = std::move(*pieces);
  return result;
}

std::optional<PolygonSplit> split_by_curve(const std::vector<Vec3>& polygon,
                                           const std::vector<Vec3>& curve,
                                           const SphericalTolerance& tol) {
  if (polygon.size() < 3 || curve.size() < 3) return std::nullopt;
  const auto xs = find_crossings(polygon, curve, tol);
  if (!xs || xs->size() != 2 || (*xs)[0].entering == (*xs)[1].entering) return std::nullopt;
  const Crossing& in = (*xs)[0].entering ? (*xs)[0] : (*xs)[1];
  const Crossing& out = (*xs)[0].entering ? (*xs)[1] : (*xs)[0];
  // The chord: the part of the curve inside the polygon, which must be simple.
  std::vector<Vec3> chord{in.x};
  append_forward(curve, in.ce, in.ct, out.ce, out.ct, chord);
  chord.push_back(out.x);
  if (!chain_is_simple(chord, false, tol)) return std::nullopt;
  PolygonSplit split;
  split.inside = chord;
  append_forward(polygon, out.pe, out.pt, in.pe, in.pt, split.inside);
  split.outside.assign(chord.rbegin(), chord.rend());
  append_forward(polygon, in.pe, in.pt, out.pe, out.pt, split.outside);
  if (split.inside.size() < 3 || split.outside.size() < 3) return std::nullopt;
  split.crossing[0] = in.x, split.polygon_edge[0] = in.pe;
  split.crossing[1] = out.x, split.polygon_edge[1] = out.pe;
  return split;
}

}  // namespace sherd

namespace sherd {

PolygonLocator::PolygonLocator(const std::vector<Vec3>& outline) : outline_(outline) {
  if (outline.size() < 3) return;
  if (const auto c = hemisphere_centre(outline, 1e-9)) {
    reference_ = -*c;
    reference_inside_ = false;
    return;
  }
  if (const auto c = hemisphere_centre(reversed(outline), 1e-9)) {
    reference_ = -*c;
    reference_inside_ = true;
    return;
  }
  // Neither side fits a hemisphere: step off the longest edge to its left, by
  // less than the clearance of every other edge from that point.
  std::size_t best = 0;
  for (std::size_t i = 1; i < outline.size(); ++i)
    if (arc_length(outline[i], outline[(i + 1) % outline.size()]) >
        arc_length(outline[best], outline[(best + 1) % outline.size()]))
      best = i;
  const Vec3& a = outline[best];
  const Vec3& b = outline[(best + 1) % outline.size()];
  const Vec3 mid = normalized(a + b);
  const Vec3 left = normalized(cross(a, b));
  double clearance = 0.25 * arc_length(a, b);
  for (std::size_t i = 0; i < outline.size(); ++i)
    if (i != best)
      clearance =
          std::min(clearance, distance_to_arc(mid, outline[i], outline[(i + 1) % outline.size()]));
  reference_ = normalized(mid + left * std::tan(0.5 * clearance));
  reference_inside_ = true;
}

int PolygonLocator::crossings(const Vec3& s, const Vec3& t) const {
  const Vec3 nst = cross(s, t);
  const std::size_t n = outline_.size();
  int count = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3& c = outline_[i];
    const Vec3& d = outline_[(i + 1) % n];
    // Signs with 0 counted as positive: a vertex on the path is nudged off it.
    const bool sc = dot(nst, c) >= 0, sd = dot(nst, d) >= 0;
    if (sc == sd) continue;
    const Vec3 ncd = cross(c, d);
    const bool sa = dot(ncd, s) >= 0, sb = dot(ncd, t) >= 0;
    if (sa == sb || sd != sa) continue;
    ++count;
  }
  return count;
}

bool PolygonLocator::contains(const Vec3& p) const {
  if (outline_.size() < 3) return false;
  int count;
  if (dot(reference_, p) > -0.5) {
    count = crossings(reference_, p);
  } else {
    // Too close to the antipode for one minor arc: go by way of a point at
    // right angles to the reference.
    Vec3 w = p - reference_ * dot(p, reference_);
    if (norm(w) < 1e-6)
      w = cross(reference_, std::abs(reference_.x) < 0.9 ? Vec3{1, 0, 0} : Vec3{0, 1, 0});
    w = normalized(w);
    count = crossings(reference_, w) + crossings(w, p);
  }
  return ((count % 2) == 1) != reference_inside_;
}

bool polygon_contains(const std::vector<Vec3>& outline, const Vec3& p) {
  return PolygonLocator(outline).contains(p);
}

namespace {

struct Point2 {
  double x, y;
};

// Squared distance from q to segment a-b in the plane.
double segment_distance2(const Point2& q, const Point2& a, const Point2& b) {
  const double dx = b.x - a.x, dy = b.y - a.y;
  const double len2 = dx * dx + dy * dy;
  double t = len2 > 0 ? ((q.x - a.x) * dx + (q.y - a.y) * dy) / len2 : 0;
  t = std::clamp(t, 0.0, 1.0);
  const double ex = a.x + t * dx - q.x, ey = a.y + t * dy - q.y;
  return ex * ex + ey * ey;
}

bool planar_contains(const std::vector<Point2>& poly, const Point2& q) {
  bool in = false;
  for (std::size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++)
    if ((poly[i].y > q.y) != (poly[j].y > q.y) &&
        q.x < (poly[j].x - poly[i].x) * (q.y - poly[i].y) / (poly[j].y - poly[i].y) + poly[i].x)
      in = !in;
  return in;
}

}  // namespace

Vec3 interior_point(const std::vector<Vec3>& outline) {
  Vec3 best = outline.empty() ? Vec3{0, 0, 1} : outline.front();
  const auto centre = hemisphere_centre(outline, 1e-6);
  if (!centre) {
    // No hemisphere holds it (near-lunes, near-hemispheres): step inwards
    // from points spread along the boundary and keep the candidate farthest
    // from the boundary.
    const PolygonLocator locator(outline);
    const std::size_t n = outline.size();
    double best_distance = -1;
    for (std::size_t k = 0; k < 32; ++k) {
      const std::size_t i = k * n / 32;
      const Vec3& a = outline[i];
      const Vec3& b = outline[(i + 1) % n];
      const Vec3 mid = normalized(a + b);
      const Vec3 left = normalized(cross(a, b));
      for (double step : {1.0, 0.5, 0.25, 0.1, 0.03}) {
        const Vec3 p = normalized(mid * std::cos(step) + left * std::sin(step));
        if (!locator.contains(p)) continue;
        double d = std::numeric_limits<double>::max();
        for (std::size_t j = 0; j < n && d > best_distance; ++j)
          d = std::min(d, distance_to_arc(p, outline[j], outline[(j + 1) % n]));
        if (d > best_distance) best_distance = d, best = p;
      }
    }
    return best;
  }
  // In the gnomonic projection around the centre (great arcs become segments,
  // so inside stays inside): the grid point farthest from the boundary, then a
  // finer grid around it.
  const Vec3 c = *centre;
  const auto [u, w] = disc_frame(c);
  std::vector<Point2> poly;
  poly.reserve(outline.size());
  double lo_x = 1e300, hi_x = -1e300, lo_y = 1e300, hi_y = -1e300;
  for (const Vec3& v : outline) {
    const Point2 q{dot(v, u) / dot(v, c), dot(v, w) / dot(v, c)};
    lo_x = std::min(lo_x, q.x), hi_x = std::max(hi_x, q.x);
    lo_y = std::min(lo_y, q.y), hi_y = std::max(hi_y, q.y);
    poly.push_back(q);
  }
  Point2 best2{0, 0};
  double best_d2 = -1;
  auto consider = [&](const Point2& q) {
    double d2 = std::numeric_limits<double>::max();
    for (std::size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
      d2 = std::min(d2, segment_distance2(q, poly[j], poly[i]));
      if (d2 <= best_d2) return;
    }
    if (planar_contains(poly, q)) best_d2 = d2, best2 = q;
  };
  Point2 mid{0.5 * (lo_x + hi_x), 0.5 * (lo_y + hi_y)};
  double sx = (hi_x - lo_x) / 5, sy = (hi_y - lo_y) / 5;
  for (int round = 0; round < 3; ++round) {
    for (int i = -2; i <= 2; ++i)
      for (int j = -2; j <= 2; ++j) consider({mid.x + i * sx, mid.y + j * sy});
    if (best_d2 >= 0) mid = best2;
    sx /= 2.5, sy /= 2.5;
  }
  if (best_d2 < 0) return best;
  return normalized(c + u * best2.x + w * best2.y);
}

}  // namespace sherd
