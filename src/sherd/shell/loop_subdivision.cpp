#include "sherd/shell/loop_subdivision.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/subdivision_method_3.h>

#include <array>
#include <cstdint>
#include <vector>

namespace sherd {

TriMesh loop_subdivided(const TriMesh& m, int rounds) {
  if (rounds <= 0) return m;
  using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
  using Mesh = CGAL::Surface_mesh<Kernel::Point_3>;
  Mesh sm;
  std::vector<Mesh::Vertex_index> v;
  v.reserve(m.vertices.size());
  for (const Vec3& p : m.vertices) v.push_back(sm.add_vertex(Kernel::Point_3(p.x, p.y, p.z)));
  for (const auto& t : m.triangles) sm.add_face(v[t[0]], v[t[1]], v[t[2]]);
  CGAL::Subdivision_method_3::Loop_subdivision(
      sm, CGAL::parameters::number_of_iterations(static_cast<unsigned>(rounds)));
  TriMesh out;
  std::vector<std::uint32_t> index(sm.number_of_vertices());
  for (Mesh::Vertex_index i : sm.vertices()) {
    index[i] = static_cast<std::uint32_t>(out.vertices.size());
    const auto& p = sm.point(i);
    out.vertices.push_back({p.x(), p.y(), p.z()});
  }
  for (Mesh::Face_index f : sm.faces()) {
    std::array<std::uint32_t, 3> t{};
    int k = 0;
    for (Mesh::Vertex_index i : sm.vertices_around_face(sm.halfedge(f)))
      if (k < 3) t[k++] = index[i];
    if (k == 3) out.triangles.push_back(t);
  }
  return out;
}

}  // namespace sherd
