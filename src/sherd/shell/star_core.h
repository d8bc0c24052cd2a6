#pragma once

#include <optional>

#include "sherd/mesh/mesh.h"

namespace sherd {

//! The core cut to what O sees: its radial kernel from O (the origin).
struct StarCore {
  TriMesh core;       //!< closed, outward: along each direction, O to the first exit
  double volume = 0;  //!< of `core`, mm³
  //! The original core's volume that O does not see (beyond the first exit of
  //! each ray: limbs, overhangs), mm³, measured along the rays; 0 when O sees it all.
  double hidden_volume = 0;
  //! Volume removed besides, to keep the surface within max_slope_deg of the rays, mm³.
  double lowered_volume = 0;
  int directions = 0;  //!< rays cast (vertices of the cube-map sphere)
};

//! The part of a closed `core` that O sees directly: along every direction d
//! the segment from O to where the ray first leaves the core. A piece cut by a
//! cone from O never wraps around such a core (a core limb, ear or overhang
//! that a piece would lock onto is cut away; that space then belongs to the
//! shell). Rays are cast from the vertices of a cube-map sphere whose spacing
//! at the core's farthest point is about `spacing` mm (at most 320 per cube
//! edge). With `max_slope_deg` in (0, 90) the core is lowered further where
//! its surface would lean more than that from the ray through it (a steep
//! flank a piece would hook behind when pulled off along its middle).
//! Nothing when O does not lie inside the core.
std::optional<StarCore> star_shaped_core(const TriMesh& core, double spacing,
                                         double max_slope_deg = 0);

}  // namespace sherd
