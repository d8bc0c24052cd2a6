#pragma once

#include <vector>

#include "sherd/mesh/mesh.h"

namespace sherd {

//! Level sets of one closed solid's signed distance, meshed.
struct LevelSetOffsets {
  std::vector<TriMesh> surfaces;  //!< one per requested depth, outward oriented (may be empty)
  double deepest = 0;             //!< largest interior distance seen (capped by the band), mm
  bool deepest_capped = false;    //!< true when the interior is deeper than the band reaches
};

//! The surfaces {d = -depth} of the signed distance d of a closed mesh, on a
//! grid of `voxel` mm with an interior band reaching past the largest depth
//! (OpenVDB meshToSignedDistanceField + volumeToMesh). The only place that
//! includes OpenVDB. `adaptivity` in [0, 1] merges flat regions (0: uniform).
LevelSetOffsets level_set_offsets(const TriMesh& closed, double voxel,
                                  const std::vector<double>& depths, double adaptivity);

//! The same for a triangle soup whose inside OpenVDB's flood fill cannot find
//! (gaps, flipped, overlapping or self-intersecting parts): the sign comes
//! from its generalized winding number (mesh/winding.h), so a depth of 0
//! meshes a closed outer surface for it.
LevelSetOffsets winding_level_set_offsets(const TriMesh& soup, double voxel,
                                          const std::vector<double>& depths, double adaptivity);

//! The surface of the union of balls of `radius` around `points` on a grid of `voxel`
//! (OpenVDB particlesToSdf + volumeToMesh), outward oriented: the outer surface and, as
//! parts of negative volume, the walls of the cavities the balls enclose.
TriMesh ball_union_surface(const std::vector<Vec3>& points, double voxel, double radius);

//! Largest interior distance of a closed mesh (full interior fill), mm.
double deepest_interior_distance(const TriMesh& closed, double voxel);

}  // namespace sherd
