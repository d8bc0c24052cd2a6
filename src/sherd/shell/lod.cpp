#include "sherd/shell/lod.h"

#include <meshoptimizer.h>

#include <algorithm>
#include <vector>

#include "sherd/mesh/measure.h"
#include "sherd/mesh/weld.h"

namespace sherd {
namespace {

// meshoptimizer's edge collapses down to `target_triangles`, or as far as a
// relative error of `relative_error` (of the mesh's extent) allows.
TriMesh collapse(const TriMesh& mesh, std::size_t target_triangles, float relative_error) {
  std::vector<float> positions;
  positions.reserve(3 * mesh.vertices.size());
  for (const Vec3& v : mesh.vertices)
    positions.insert(positions.end(),
                     {static_cast<float>(v.x), static_cast<float>(v.y), static_cast<float>(v.z)});
  std::vector<unsigned int> indices;
  indices.reserve(3 * mesh.triangles.size());
  for (const auto& t : mesh.triangles) indices.insert(indices.end(), t.begin(), t.end());
  std::vector<unsigned int> out(indices.size());
  float error = 0;
  std::size_t n = meshopt_simplify(out.data(), indices.data(), indices.size(), positions.data(),
                                   mesh.vertices.size(), 3 * sizeof(float), 3 * target_triangles,
                                   relative_error, meshopt_SimplifyLockBorder, &error);
  TriMesh result;
  result.vertices = mesh.vertices;
  for (std::size_t i = 0; i + 2 < n; i += 3)
    result.triangles.push_back({out[i], out[i + 1], out[i + 2]});
  return weld(result);  // drops the unused vertices
}

}  // namespace

TriMesh simplify(const TriMesh& mesh, std::size_t target_triangles) {
  if (mesh.triangles.size() <= target_triangles) return mesh;
  // The error bound is relative to the mesh extent; 1 lets it reach the target.
  return collapse(mesh, target_triangles, 1.0f);
}

TriMesh simplify_within(const TriMesh& mesh, double max_error) {
  Vec3 size = bounding_box(mesh).size();
  double extent = std::max({size.x, size.y, size.z});
  if (mesh.triangles.empty() || !(extent > 0)) return mesh;
  return collapse(mesh, 0, static_cast<float>(max_error / extent));
}

}  // namespace sherd
