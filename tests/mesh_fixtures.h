#pragma once

// Small meshes the mesh tests share.
#include "sherd/mesh/mesh.h"

namespace sherd::test {

//! Closed, outward-oriented cube of side s with its lowest corner at o.
inline TriMesh cube(Vec3 o = {}, double s = 1) {
  TriMesh m;
  for (int i = 0; i < 8; ++i)
    m.vertices.push_back(o + Vec3{double(i & 1), double((i >> 1) & 1), double((i >> 2) & 1)} * s);
  m.triangles = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                 {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  return m;
}

}  // namespace sherd::test
