#pragma once

#include "sherd/mesh/mesh.h"

namespace sherd {

//! `rounds` Loop subdivisions of an oriented manifold triangle mesh (CGAL's; a boundary is kept
//! by Loop's border mask): the facets of a coarse surface rounded off, which shrinks it by a
//! fraction of an edge where it is convex. `rounds` <= 0 returns the mesh as it is.
TriMesh loop_subdivided(const TriMesh& mesh, int rounds);

}  // namespace sherd
