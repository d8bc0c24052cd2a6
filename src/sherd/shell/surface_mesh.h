#pragma once

// TriMesh from CGAL's Surface_mesh, for the shell's CGAL users (include in .cpp files only: it
// pulls in CGAL).

#include <CGAL/Surface_mesh.h>

#include <array>
#include <cstdint>
#include <vector>

#include "sherd/mesh/mesh.h"

namespace sherd {

//! The triangles of `sm` as a TriMesh, vertices in `sm`'s order (faces of other sizes skipped).
template <class Point>
TriMesh from_surface_mesh(const CGAL::Surface_mesh<Point>& sm) {
  using Mesh = CGAL::Surface_mesh<Point>;
  TriMesh out;
  std::vector<std::uint32_t> index(sm.number_of_vertices() + sm.number_of_removed_vertices());
  for (typename Mesh::Vertex_index i : sm.vertices()) {
    index[i] = static_cast<std::uint32_t>(out.vertices.size());
    const Point& p = sm.point(i);
    out.vertices.push_back({p.x(), p.y(), p.z()});
  }
  for (typename Mesh::Face_index f : sm.faces()) {
    std::array<std::uint32_t, 3> t{};
    int k = 0;
    for (typename Mesh::Vertex_index i : sm.vertices_around_face(sm.halfedge(f)))
      if (k < 3) t[k++] = index[i];
    if (k == 3) out.triangles.push_back(t);
  }
  return out;
}

}  // namespace sherd
