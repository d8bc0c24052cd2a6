#include "sherd/print/orient.h"

#include <fmt/format.h>
#include <libqhull_r/qhull_ra.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numbers>
#include <string>

#include "sherd/base/errors.h"

namespace sherd {
namespace {

struct HullFace {
  Vec3 normal;
  double area = 0;
};

// Faces of the convex hull of the vertices (coplanar facets merged by Qhull's
// defaults), or none when Qhull cannot build it (a flat or tiny part).
std::vector<HullFace> hull_faces(const std::vector<Vec3>& points) {
  std::vector<HullFace> faces;
  if (points.size() < 4) return faces;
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
      faces.push_back(
          {normalized(Vec3{facet->normal[0], facet->normal[1], facet->normal[2]}), facet->f.area});
    }
  }
  qh_freeqhull(qh, !qh_ALL);
  int curlong = 0, totlong = 0;
  qh_memfreeshort(qh, &curlong, &totlong);
  std::fclose(messages);
  std::free(text);
  return faces;
}

}  // namespace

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

Mat3 rotation_z(double angle) {
  Mat3 r;
  r.m[0][0] = std::cos(angle);
  r.m[0][1] = -std::sin(angle);
  r.m[1][0] = std::sin(angle);
  r.m[1][1] = std::cos(angle);
  return r;
}

Overhang measure_overhang(const TriMesh& mesh, const Mat3& r, const std::vector<bool>& outer,
                          const OrientOptions& opt) {
  Overhang o;
  double zmin = 1e300, zmax = -1e300;
  for (const Vec3& v : mesh.vertices) {
    const double z = dot(Vec3{r.m[2][0], r.m[2][1], r.m[2][2]}, v);
    zmin = std::min(zmin, z);
    zmax = std::max(zmax, z);
  }
  if (mesh.vertices.empty()) return o;
  o.height = zmax - zmin;
  const Vec3 row_z{r.m[2][0], r.m[2][1], r.m[2][2]};
  const double steep = std::sin(opt.overhang_deg * std::numbers::pi / 180);
  for (std::size_t i = 0; i < mesh.triangles.size(); ++i) {
    const auto& t = mesh.triangles[i];
    const Vec3& a = mesh.vertices[t[0]];
    const Vec3& b = mesh.vertices[t[1]];
    const Vec3& c = mesh.vertices[t[2]];
    const Vec3 n = cross(b - a, c - a);
    const double twice = norm(n);
    if (twice == 0) continue;
    const double nz = dot(row_z, n) / twice;  // z of the rotated unit normal
    if (-nz <= steep) continue;
    const double area = 0.5 * twice;
    const double top = std::max({dot(row_z, a), dot(row_z, b), dot(row_z, c)}) - zmin;
    if (top <= opt.bed_contact) {
      o.contact += area;
      continue;
    }
    o.area += area;
    if (i < outer.size() && outer[i]) o.outer_area += area;
  }
  return o;
}

std::vector<Vec3> candidate_directions(const TriMesh& mesh, const std::vector<Vec3>& extra,
                                       int hull_count) {
  std::vector<Vec3> dirs = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  for (const Vec3& e : extra)
    if (norm(e) > 0) dirs.push_back(normalized(e));
  std::vector<HullFace> faces = hull_faces(mesh.vertices);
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

Orientation choose_orientation(const TriMesh& mesh, const std::vector<bool>& outer,
                               const std::vector<Vec3>& extra, const OrientOptions& opt,
                               const Misfit& misfit) {
  struct Tried {
    Vec3 down;
    Mat3 r;
    Overhang o;
  };
  std::vector<Tried> tried;
  const std::vector<Vec3> dirs = candidate_directions(mesh, extra, opt.hull_candidates);
  double least_misfit = 1e300;
  for (const Vec3& d : dirs) {
    Mat3 r = rotation_down(d);
    if (misfit) {
      const double m = misfit(r);
      least_misfit = std::min(least_misfit, m);
      if (m > 1) continue;
    }
    tried.push_back({d, r, measure_overhang(mesh, r, outer, opt)});
  }
  if (tried.empty())
    throw GeometryError(fmt::format("none of {} orientations fits: the best is {:.0f} % too large",
                                    dirs.size(), 100 * (least_misfit - 1)));
  // Stable ones only, unless none is.
  const bool any_stable = std::any_of(
      tried.begin(), tried.end(), [&](const Tried& t) { return t.o.contact >= opt.min_contact; });
  if (any_stable)
    tried.erase(std::remove_if(tried.begin(), tried.end(),
                               [&](const Tried& t) { return t.o.contact < opt.min_contact; }),
                tried.end());
  double least = 1e300;
  for (const Tried& t : tried) least = std::min(least, t.o.area);
  // Within the slack: least outer face on supports, then most contact with the bed.
  const double bound = least * (1 + opt.outer_slack) + 1.0;
  const Tried* best = nullptr;
  for (const Tried& t : tried) {
    if (t.o.area > bound) continue;
    if (!best || t.o.outer_area < best->o.outer_area - 1.0 ||
        (std::abs(t.o.outer_area - best->o.outer_area) <= 1.0 &&
         (t.o.area < best->o.area - 1.0 ||
          (std::abs(t.o.area - best->o.area) <= 1.0 && t.o.contact > best->o.contact))))
      best = &t;
  }
  Orientation out;
  out.rotation = best->r;
  out.down = best->down;
  out.overhang = best->o;
  out.as_modelled = measure_overhang(mesh, Mat3{}, outer, opt);
  out.candidates = static_cast<int>(dirs.size());
  return out;
}

TriMesh place_on_bed(const TriMesh& mesh, const Mat3& r) {
  TriMesh out = mesh;
  Vec3 lo{1e300, 1e300, 1e300};
  for (Vec3& v : out.vertices) {
    v = r * v;
    lo = {std::min(lo.x, v.x), std::min(lo.y, v.y), std::min(lo.z, v.z)};
  }
  for (Vec3& v : out.vertices) v -= lo;
  return out;
}

}  // namespace sherd
