#pragma once

#include <cstdint>

#include "sherd/mesh/mesh.h"

namespace sherd {

//! Appends `part` (with its own vertex list) to `mesh`: its vertices after mesh's, its
//! triangles' indices shifted by as many. Nothing is welded.
inline void append_part(TriMesh& mesh, const TriMesh& part) {
  const auto base = static_cast<std::uint32_t>(mesh.vertices.size());
  mesh.vertices.insert(mesh.vertices.end(), part.vertices.begin(), part.vertices.end());
  for (auto t : part.triangles) mesh.triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
}

}  // namespace sherd
