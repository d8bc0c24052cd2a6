#pragma once

#include <array>
#include <vector>

#include "sherd/base/vec3.h"

namespace sherd {

//! Triangles over unit directions: the outline's vertices first, then Steiner points.
struct CapTriangulation {
  std::vector<Vec3> directions;               //!< unit vectors
  std::vector<std::array<int, 3>> triangles;  //!< counter-clockwise seen from outside
};

//! det(a, b, c) = a . (b x c): positive when a, b, c turn left seen from outside.
inline double orient(const Vec3& a, const Vec3& b, const Vec3& c) { return dot(a, cross(b, c)); }

//! Triangulates a simple counter-clockwise spherical polygon without splitting
//! its edges: a fan from one interior Steiner point when the polygon is
//! star-shaped from its centre (convex cells, hemispheres, lunes), otherwise
//! ear clipping on the sphere. Throws GeometryError when neither works.
CapTriangulation triangulate_spherical_polygon(const std::vector<Vec3>& outline);

//! Splits interior edges longer than max_edge_rad at their great-circle
//! midpoints, longest first; the first outline_size directions form the
//! outline, whose edges are never split.
void refine_cap(CapTriangulation& cap, int outline_size, double max_edge_rad);

//! Signed solid angle of the spherical triangle a, b, c (Van Oosterom-Strackee).
double solid_angle(const Vec3& a, const Vec3& b, const Vec3& c);

}  // namespace sherd
