#pragma once

#include <cstddef>

#include "sherd/base/vec3.h"
#include "sherd/mesh/mesh.h"

namespace sherd {

//! A half-space: the points x with dot(normal, x) >= offset.
struct HalfSpace {
  Vec3 normal;        //!< unit length
  double offset = 0;  //!< mm
};

//! Statistics of one plane cut.
struct ClipStats {
  std::size_t cap_loops = 0;  //!< closed cut curves
  std::size_t forced_ears =
      0;                   //!< cap triangles clipped without a clean ear (0 for any ordinary input)
  double offset_used = 0;  //!< the plane's offset after moving it off the vertices
};

//! The part of a closed, consistently oriented mesh on the kept side of the
//! half-space, closed with a flat cap in the plane (moved towards the removed
//! side by multiples of clearance_mm until no vertex lies within clearance_mm).
//! The result is closed and oriented like the input. Throws GeometryError if
//! the input's cut curve is not a set of closed loops (an open mesh).
TriMesh clip_closed(const TriMesh& mesh, HalfSpace keep, double clearance_mm = 1e-3,
                    ClipStats* stats = nullptr);

}  // namespace sherd
