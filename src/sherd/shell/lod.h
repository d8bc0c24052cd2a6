#pragma once

#include <cstddef>

#include "sherd/mesh/mesh.h"

namespace sherd {

//! A simplified copy for previews (paper: 800 faces) by meshoptimizer's
//! edge-collapse simplifier. Open borders (a mouth) are locked, so a closed
//! mesh stays closed and an open one keeps its rim; the result is welded and
//! may stop above the target when no collapse keeps the error small enough.
TriMesh simplify(const TriMesh& mesh, std::size_t target_triangles);

}  // namespace sherd
