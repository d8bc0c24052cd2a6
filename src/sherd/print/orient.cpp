#include "sherd/print/orient.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numbers>
#include <string>

#include "sherd/base/errors.h"

namespace sherd {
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

Orientation choose_orientation(const TriMesh& mesh, const std::vector<bool>& outer,
                               const std::vector<Vec3>& extra, const OrientOptions& opt,
                               const Misfit& misfit) {
  struct Tried {
    Vec3 down;
    Mat3 r;
    Overhang o;
  };
  std::vector<Tried> tried;
  const std::vector<Vec3> dirs = candidate_directions(mesh.vertices, extra, opt.hull_candidates);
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
