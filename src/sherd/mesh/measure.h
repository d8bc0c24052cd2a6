#pragma once

#include "sherd/mesh/mesh.h"

namespace sherd {

//! Axis-aligned bounding box.
struct Box {
  Vec3 min{1e300, 1e300, 1e300};
  Vec3 max{-1e300, -1e300, -1e300};
  bool empty() const { return min.x > max.x; }
  Vec3 size() const { return max - min; }
  Vec3 centre() const { return (min + max) * 0.5; }
};

//! Bounding box of the vertices that triangles use.
Box bounding_box(const TriMesh& mesh);
//! Signed volume by the divergence theorem; positive for an outward-oriented closed mesh.
double signed_volume(const TriMesh& mesh);
//! Total triangle area.
double surface_area(const TriMesh& mesh);

}  // namespace sherd
