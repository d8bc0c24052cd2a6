#pragma once

#include <vector>

#include "sherd/base/vec3.h"

namespace sherd {

//! Great-circle distance between two unit vectors, in radians (robust near 0 and pi).
double arc_length(const Vec3& a, const Vec3& b);

//! Signed area (solid angle) of the spherical triangle a, b, c of unit vectors:
//! positive when counter-clockwise seen from outside (Van Oosterom-Strackee).
double spherical_triangle_area(const Vec3& a, const Vec3& b, const Vec3& c);

//! Area of the region to the left of a simple closed spherical polygon (the
//! inside of a counter-clockwise outline), in [0, 4 pi). Works for polygons
//! larger than a hemisphere.
double spherical_polygon_area(const std::vector<Vec3>& outline);

//! True if unit vector p lies inside (or within tol of the edge of) a convex
//! counter-clockwise spherical polygon such as a Voronoi cell.
bool convex_polygon_contains(const std::vector<Vec3>& outline, const Vec3& p, double tol = 1e-12);

//! Rotation by Euler angles in degrees, applied about x, then y, then z.
Mat3 rotation_from_euler_degrees(const Vec3& degrees);

}  // namespace sherd
