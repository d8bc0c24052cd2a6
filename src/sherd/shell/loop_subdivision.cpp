#include "sherd/shell/loop_subdivision.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/subdivision_method_3.h>

#include <array>
#include <cstdint>
#include <vector>

#include "sherd/shell/surface_mesh.h"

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
  return from_surface_mesh(sm);
}

}  // namespace sherd
