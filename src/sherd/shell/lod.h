#pragma once

#include <cstddef>

#include "sherd/mesh/mesh.h"

namespace sherd {

//! A simplified copy for previews (paper: 800 faces) by meshoptimizer's
//! edge-collapse simplifier. Open borders (a mouth) are locked, so a closed
//! mesh stays closed and an open one keeps its rim; the result is welded and
//! may stop above the target when no collapse keeps the error small enough.
TriMesh simplify(const TriMesh& mesh, std::size_t target_triangles);

//! A simplified copy that departs from the mesh by about `max_error` mm at
//! most (meshoptimizer's own error measure), as few triangles as that allows:
//! a level-set surface at 1 mm voxels (hundreds of thousands of triangles on
//! a smooth surface) shrinks tenfold at 0.1 mm. Borders locked, as simplify.
TriMesh simplify_within(const TriMesh& mesh, double max_error);

}  // namespace sherd
