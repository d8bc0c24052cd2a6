#include "sherd/mesh/bed_fit.h"

#include <libqhull_r/qhull_ra.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace sherd {
namespace {

struct HullFace {
  Vec3 normal;
  double area = 0;
};

struct Hull {
  std::vector<HullFace> faces;
  std::vector<Vec3> vertices;
};

// The convex hull of the points (coplanar facets merged by Qhull's defaults), or nothing
// when Qhull cannot build it (a flat or tiny part).
Hull convex_hull(const std::vector<Vec3>& points) {
  Hull hull;
  if (points.size() < 4) return hull;
  std::vector<coordT> coords;
  coords.reserve(3 * points.size());
  for (const Vec3& p : points) coords.insert(coords.end(), {p.x, p.y, p.z});
  char* text = nullptr;
  std::size_t text_size = 0;
  FILE* messages = open_memstream(&text, &text_size);
  qhT qh_storage;
  qhT* qh = &qh_storage;
  qh_zero(qh, messages);
  char command[] = "qhull";
  const int status = qh_new_qhull(qh, 3, static_cast<int>(points.size()), coords.data(), False,
                                  command, nullptr, messages);
  if (status == 0) {
    qh_getarea(qh, qh->facet_list);
    facetT* facet;
    FORALLfacets {
      hull.faces.push_back(
          {normalized(Vec3{facet->normal[0], facet->normal[1], facet->normal[2]}), facet->f.area});
    }
    vertexT* vertex;
    FORALLvertices {
      hull.vertices.push_back({vertex->point[0], vertex->point[1], vertex->point[2]});
    }
  }
  qh_freeqhull(qh, !qh_ALL);
  int curlong = 0, totlong = 0;
  qh_memfreeshort(qh, &curlong, &totlong);
  std::fclose(messages);
  std::free(text);
  return hull;
}

struct P2 {
  double x, y;
};

double cross2(const P2& o, const P2& a, const P2& b) {
  return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
}

// Andrew's monotone chain.
std::vector<P2> convex_hull_2d(std::vector<P2> p) {
  std::sort(p.begin(), p.end(),
            [](const P2& a, const P2& b) { return a.x < b.x || (a.x == b.x && a.y < b.y); });
  p.erase(std::unique(p.begin(), p.end(),
                      [](const P2& a, const P2& b) { return a.x == b.x && a.y == b.y; }),
          p.end());
  if (p.size() < 3) return p;
  std::vector<P2> h(2 * p.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && cross2(h[k - 2], h[k - 1], p[i]) <= 0) --k;
    h[k++] = p[i];
  }
  for (std::size_t i = p.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && cross2(h[k - 2], h[k - 1], p[i - 1]) <= 0) --k;
    h[k++] = p[i - 1];
  }
  h.resize(k - 1);
  return h;
}

std::vector<Vec3> directions(const std::vector<HullFace>& hull_faces,
                             const std::vector<Vec3>& extra, int hull_count) {
  std::vector<Vec3> dirs = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  for (const Vec3& e : extra)
    if (norm(e) > 0) dirs.push_back(normalized(e));
  std::vector<HullFace> faces = hull_faces;
  std::sort(faces.begin(), faces.end(),
            [](const HullFace& a, const HullFace& b) { return a.area > b.area; });
  for (const HullFace& f : faces) {
    if (static_cast<int>(dirs.size()) >= 6 + static_cast<int>(extra.size()) + hull_count) break;
    // Nearly the same direction as one already tried (within about 3°): skip.
    bool near = std::any_of(dirs.begin(), dirs.end(),
                            [&](const Vec3& d) { return dot(d, f.normal) > 0.9986; });
    if (!near) dirs.push_back(f.normal);
  }
  return dirs;
}

}  // namespace

Footprint min_area_footprint(const std::vector<Vec3>& points) {
  std::vector<P2> pts;
  pts.reserve(points.size());
  for (const Vec3& v : points) pts.push_back({v.x, v.y});
  std::vector<P2> hull = convex_hull_2d(std::move(pts));
  Footprint best;
  double best_area = 1e300;
  auto try_angle = [&](double a) {
    const double c = std::cos(a), s = std::sin(a);
    double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
    for (const P2& p : hull) {
      const double x = c * p.x - s * p.y, y = s * p.x + c * p.y;
      x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
    }
    if ((x1 - x0) * (y1 - y0) < best_area - 1e-9) {
      best_area = (x1 - x0) * (y1 - y0);
      best = {a, x1 - x0, y1 - y0};
    }
  };
  try_angle(0);
  for (std::size_t i = 0; i < hull.size(); ++i) {
    const P2& a = hull[i];
    const P2& b = hull[(i + 1) % hull.size()];
    try_angle(-std::atan2(b.y - a.y, b.x - a.x));  // this edge along X
  }
  if (best.depth > best.width) {
    best.angle += std::acos(0.0);
    std::swap(best.width, best.depth);
  }
  return best;
}

Mat3 rotation_down(const Vec3& d_in) {
  const Vec3 d = normalized(d_in);
  const Vec3 t{0, 0, -1};
  const double c = dot(d, t);
  Mat3 r;
  if (c > 1 - 1e-12) return r;
  if (c < -1 + 1e-12) {  // d = +z: half a turn about x
    r.m[1][1] = -1;
    r.m[2][2] = -1;
    return r;
  }
  // Rodrigues: rotation about k = d × t by the angle between them.
  const Vec3 v = cross(d, t);
  const double k = 1 / (1 + c);
  const double vx[3][3] = {{0, -v.z, v.y}, {v.z, 0, -v.x}, {-v.y, v.x, 0}};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      double vv = 0;
      for (int l = 0; l < 3; ++l) vv += vx[i][l] * vx[l][j];
      r.m[i][j] = (i == j ? 1.0 : 0.0) + vx[i][j] + k * vv;
    }
  return r;
}

std::vector<Vec3> hull_vertices(const std::vector<Vec3>& points) {
  Hull hull = convex_hull(points);
  return hull.vertices.empty() ? points : hull.vertices;
}

std::vector<Vec3> candidate_directions(const std::vector<Vec3>& points,
                                       const std::vector<Vec3>& extra, int hull_count) {
  return directions(convex_hull(points).faces, extra, hull_count);
}

namespace {

// The points turned by r: their least-area footprint and their height.
struct Laid {
  Footprint footprint;
  double height = 0;
};
Laid lay(const std::vector<Vec3>& points, const Mat3& r) {
  std::vector<Vec3> turned;
  turned.reserve(points.size());
  double z0 = 1e300, z1 = -1e300;
  for (const Vec3& p : points) {
    turned.push_back(r * p);
    z0 = std::min(z0, turned.back().z), z1 = std::max(z1, turned.back().z);
  }
  return {min_area_footprint(turned), z1 - z0};
}

double misfit_of(const Laid& l, const Bed& bed, double margin) {
  const Footprint& f = l.footprint;
  const double wx = bed.x - 2 * margin, wy = bed.y - 2 * margin;
  const double flat =
      std::min(std::max(f.width / wx, f.depth / wy), std::max(f.depth / wx, f.width / wy));
  return std::max(l.height / bed.z, flat);
}

}  // namespace

double bed_misfit(const std::vector<Vec3>& points, const Mat3& r, const Bed& bed, double margin) {
  if (points.empty()) return 0;
  return misfit_of(lay(points, r), bed, margin);
}

BedFit best_bed_fit(const std::vector<Vec3>& points, const std::vector<Vec3>& extra, const Bed& bed,
                    double margin, int hull_count) {
  Hull hull = convex_hull(points);
  const std::vector<Vec3>& pts = hull.vertices.empty() ? points : hull.vertices;
  BedFit best;
  best.misfit = 1e300;
  if (pts.empty()) return {0, 0, 0, 0, {}};
  for (const Vec3& d : directions(hull.faces, extra, hull_count)) {
    const Laid l = lay(pts, rotation_down(d));
    const double m = misfit_of(l, bed, margin);
    if (m < best.misfit) best = {m, l.footprint.width, l.footprint.depth, l.height, d};
  }
  if (best.misfit == 1e300) best.misfit = 0;  // no points
  return best;
}

double longest_on_bed(const Bed& bed, double margin) {
  const double x = bed.x - 2 * margin, y = bed.y - 2 * margin;
  return std::sqrt(x * x + y * y + bed.z * bed.z);
}

std::vector<Vec3> radial_directions(const std::vector<Vec3>& points) {
  Vec3 radial;
  for (const Vec3& v : points) radial += v;
  if (points.empty() || norm(radial) == 0) return {};
  return {normalized(radial), -normalized(radial)};
}

}  // namespace sherd
