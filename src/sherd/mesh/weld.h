#pragma once

#include <cstddef>

#include "sherd/mesh/mesh.h"

namespace sherd {

//! What weld() changed, for log lines and messages.
struct WeldStats {
  std::size_t vertices_in = 0;
  std::size_t vertices_out = 0;
  std::size_t degenerate_dropped = 0;  //!< triangles that used one vertex twice after welding
};

//! Merges vertices at exactly the same position (bitwise, with -0 == +0),
//! drops triangles that repeat a vertex and vertices no triangle uses.
//! Triangle order and orientation are kept.
TriMesh weld(const TriMesh& mesh, WeldStats* stats = nullptr);

}  // namespace sherd
