#pragma once

#include <cstddef>
#include <optional>

#include "sherd/mesh/mesh.h"

namespace sherd {

//! The outer wall of a closed vessel modelled inside and out whose wall is thinner than the
//! shell a puzzle needs (a pot scanned inside and out, a hollowed bust open at its base).
struct ThinVessel {
  //! The vessel's outer wall, open at its mouth, and its other parts (handles) whole.
  TriMesh outer;
  double wall = 0;              //!< the vessel's mean wall thickness 2V/A, mm
  std::size_t outer_faces = 0;  //!< triangles of the vessel's outer wall in `outer`
  std::size_t other_parts = 0;  //!< parts beside the vessel kept whole (handles, a foot ring)
  //! Parts wholly inside the vessel (a lid sunk in its mouth, a loose part in it), dropped:
  //! the solid of the outer wall holds them already.
  std::size_t inside_parts = 0;
  //! Parts touching neither the vessel nor a part kept (a lid modelled off its rim), dropped:
  //! a puzzle is one solid.
  std::size_t apart_parts = 0;
  bool open_sheets = false;  //!< the two faces are separate sheets, not joined at the rim
};

//! The vessel is the part of `mesh` with the largest area; it must be closed around O (the
//! origin in its cavity, O seeing it in most directions) with a mean wall 2V/A under
//! `max_wall`. Its outer wall is outer_side (open at the mouth); its inner face is dropped.
//! Or the vessel's two faces are open sheets apart at the rim (a scan of the inside and the
//! outside): the largest part and an open part of at least a third of its area whose faces lie
//! under `max_wall` from it on average (the wall); the sheet whose solid (mouth closed) holds
//! the other's is the outer wall, the other dropped. A part wholly inside the outer wall's solid
//! is dropped, and so is a part apart from it (more than `gap` from it and from every part kept:
//! the level set at the shell's voxel joins what is closer); every other
//! part (a handle modelled as a separate shell, a lid on the mouth) is kept whole, for the
//! solid to be their union. Nothing for a solid (O in the material), a wall
//! as thick as `max_wall` or more, a relief, a single open sheet, or an outer wall whose solid
//! has a mean thickness under `min_solid` (no room for the shell inside it). Nothing either
//! when O lies inside any part (the winding number of all the parts at O 1/2 or more: a
//! figure's overlapping parts, a pole through a coat), nor for a closed vessel whose wall is
//! thinner than `min_wall` (a thick-walled cup is taken with `min_wall` 1.5 t and no
//! `max_wall`; the urn's wall between the two is kept as the shell).
std::optional<ThinVessel> thin_vessel_outer_wall(const TriMesh& mesh, double max_wall,
                                                 double min_solid, double gap = 0,
                                                 double min_wall = 0);

}  // namespace sherd
