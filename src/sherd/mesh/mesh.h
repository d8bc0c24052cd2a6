#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "sherd/base/vec3.h"

namespace sherd {

//! An indexed triangle mesh, in millimetres. Triangles are counter-clockwise
//! seen from outside for a correctly oriented closed solid.
struct TriMesh {
  std::vector<Vec3> vertices;
  std::vector<std::array<std::uint32_t, 3>> triangles;
};

}  // namespace sherd
