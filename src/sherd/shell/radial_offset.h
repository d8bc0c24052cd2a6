#pragma once

#include <optional>

#include "sherd/mesh/mesh.h"

namespace sherd {

//! The surface at `distance` mm outside the closed solid `core`, sampled along the rays from O
//! (the origin) through the vertices of `rays` (a closed mesh star-shaped from O, such as
//! star_shaped_core's, lying within a fraction of `distance` of `core`): each vertex moved out
//! along its ray to where its distance from `core` is `distance` (to 1e-4 mm), the triangles
//! kept. Closed, manifold and outward like `rays`, since every vertex stays on its ray. Exact
//! at its vertices where a level set is exact only to its voxel's interpolation, and at the
//! rays' spacing; meant for a core whose flanks lean at most ~60 degrees from the rays, so that
//! the distance grows along each ray outside it. Nothing when some ray finds no such point.
std::optional<TriMesh> radial_offset(const TriMesh& rays, const TriMesh& core, double distance);

}  // namespace sherd
