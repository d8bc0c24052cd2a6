#include "sherd/mesh/measure.h"

#include <algorithm>

namespace sherd {

Box bounding_box(const TriMesh& mesh) {
  Box b;
  for (const auto& t : mesh.triangles)
    for (auto i : t) {
      const Vec3& v = mesh.vertices[i];
      for (int k = 0; k < 3; ++k) {
        b.min[k] = std::min(b.min[k], v[k]);
        b.max[k] = std::max(b.max[k], v[k]);
      }
    }
  return b;
}

double signed_volume(const TriMesh& mesh) {
  // Sum of tetrahedra against a reference point near the mesh keeps the
  // terms small, so large meshes far from the origin lose no precision.
  Vec3 ref = mesh.vertices.empty() ? Vec3{} : mesh.vertices.front();
  double v = 0;
  for (const auto& t : mesh.triangles) {
    Vec3 a = mesh.vertices[t[0]] - ref, b = mesh.vertices[t[1]] - ref,
         c = mesh.vertices[t[2]] - ref;
    v += dot(a, cross(b, c));
  }
  return v / 6.0;
}

double surface_area(const TriMesh& mesh) {
  double s = 0;
  for (const auto& t : mesh.triangles) {
    const Vec3 &a = mesh.vertices[t[0]], &b = mesh.vertices[t[1]], &c = mesh.vertices[t[2]];
    s += norm(cross(b - a, c - a));
  }
  return s / 2.0;
}

}  // namespace sherd
