#pragma once

#include "sherd/base/vec3.h"
#include "sherd/mesh/mesh.h"

namespace sherd {

//! What a closed mesh (one part or several, overlapping or not) is around O, told by what it
//! encloses rather than by its mean wall: a vessel when O lies in its cavity, a region outside
//! every part (the generalized winding number of all the parts below 1/2) that the mesh
//! encloses (rays from there meet it in most directions); else a solid, however many parts
//! overlap at O (an overlap, winding number 2, is material, never a cavity).
struct ClosedKind {
  bool vessel = false;  //!< O, or `cavity`, lies in a cavity of the mesh
  //! Where O belongs: the origin when it lies in the cavity (or the mesh is a solid), else the
  //! cavity's point farthest from the surface found (on a lathed vessel's axis).
  Vec3 cavity;
  bool moved = false;    //!< `cavity` is not the origin (the box centre lies in the wall)
  double winding = 0;    //!< the winding number of all the parts at the origin
  double enclosure = 0;  //!< share of directions from `cavity` in which a ray meets the mesh
};

//! A cavity needs the mesh seen from it in at least this share of directions (a mouth of at
//! most 40 % of the sky), as the thin-vessel test asks of O.
inline constexpr double kCavityEnclosure = 0.6;
//! Away from the box centre (O in a vessel's wall, say), a point is taken for the cavity only
//! when the mesh encloses it this much: a figure's concavity (between the legs, under an arm)
//! is open far more.
inline constexpr double kMovedCavityEnclosure = 0.8;

//! Classifies the closed `mesh` around the origin (O). When O lies in no cavity and `search`,
//! looks for one on a grid over the bounding box: of the points outside every part, enclosed
//! at least kMovedCavityEnclosure and at least `min_depth` from the surface (room for a core),
//! a deep one (near the deepest found) nearest the box centre, moved across (+z is up) to the
//! farthest from the wall; the mesh is then a vessel with O to move there.
ClosedKind classify_closed(const TriMesh& mesh, bool search = true, double min_depth = 0);

}  // namespace sherd
