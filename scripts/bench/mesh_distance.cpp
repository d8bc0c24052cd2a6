// sherd_mesh_distance A B: how far two surfaces (STL, OBJ, PLY ...) lie from each other, for
// checking a cheaper level set or a simplified surface against the one it stands for. Prints
// the largest, mean and least distance of A's vertices and triangle centroids from B, and of B's
// from A (the two one-sided Hausdorff distances, sampled), in the files' units. Prints figures.
#include <fmt/format.h>

#include <algorithm>
#include <exception>

#include "sherd/mesh/raycast.h"
#include "sherd/mesh/read_mesh.h"

namespace {

// Largest, mean and least distance of a's vertices and centroids from b.
void one_side(const sherd::TriMesh& a, const sherd::TriMesh& b, const char* label) {
  const sherd::Bvh bvh = sherd::build_bvh(b);
  double most = 0, least = 1e300, sum = 0;
  std::size_t n = 0;
  sherd::Vec3 where{0, 0, 0}, nearest{0, 0, 0};
  auto add = [&](sherd::Vec3 p) {
    const double d = sherd::distance_to_surface(bvh, p);
    if (d > most) most = d, where = p;
    if (d < least) least = d, nearest = p;
    sum += d, ++n;
  };
  for (const sherd::Vec3& v : a.vertices) add(v);
  for (const auto& t : a.triangles)
    add((a.vertices[t[0]] + a.vertices[t[1]] + a.vertices[t[2]]) / 3);
  fmt::print(
      "{}: largest {:.4f} at ({:.1f}, {:.1f}, {:.1f}), mean {:.4f}, least {:.4f} at ({:.1f}, "
      "{:.1f}, {:.1f}) ({} points)\n",
      label, most, where.x, where.y, where.z, sum / double(n), least, nearest.x, nearest.y,
      nearest.z, n);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    fmt::print(stderr, "usage: sherd_mesh_distance A B (two surfaces)\n");
    return 2;
  }
  try {
    const sherd::TriMesh a = sherd::read_mesh(argv[1]), b = sherd::read_mesh(argv[2]);
    fmt::print("A {} triangles, B {} triangles\n", a.triangles.size(), b.triangles.size());
    one_side(a, b, "A from B");
    one_side(b, a, "B from A");
    return 0;
  } catch (const std::exception& e) {
    fmt::print(stderr, "sherd_mesh_distance: {}\n", e.what());
    return 1;
  }
}
