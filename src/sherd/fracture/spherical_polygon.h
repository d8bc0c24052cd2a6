#pragma once

#include <optional>
#include <vector>

#include "sherd/base/vec3.h"

namespace sherd {

// Simple spherical polygons: closed outlines of unit vectors joined by minor
// great-circle arcs; the region of an outline is the part of the sphere to its
// left (the inside of a counter-clockwise outline seen from outside).

//! Tolerances of the kernel's predicates; a configuration within them counts
//! as degenerate (touching, tangent, coincident) rather than being guessed.
struct SphericalTolerance {
  double orientation = 1e-13;   //!< |det(a, b, c)| below this is "collinear"
  double vertex = 1e-9;         //!< radians; closer vertices are near-duplicates
  double crossing_sine = 1e-7;  //!< sine of the smallest accepted crossing angle
};

//! The orientation of two arcs relative to each other.
enum class ArcCrossing { kNone, kCross, kDegenerate };

//! Whether the minor arcs a-b and c-d cross at one interior point; kDegenerate
//! when they touch, overlap, meet at an endpoint or nearly do.
ArcCrossing arcs_cross(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d,
                       const SphericalTolerance& tol = {});

//! The point where the arcs a-b and c-d cross (they must cross).
Vec3 arc_crossing_point(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d);

//! Distance in radians from unit vector p to the minor arc a-b.
double distance_to_arc(const Vec3& p, const Vec3& a, const Vec3& b);

//! True if the outline has at least 3 vertices, no near-duplicate consecutive
//! vertices, no edge spanning pi, and no two edges that cross or touch other
//! than consecutive edges at their shared vertex.
bool is_simple(const std::vector<Vec3>& outline, const SphericalTolerance& tol = {});

//! Signed area of the outline: its region's area if that is at most 2 pi,
//! otherwise that area minus 4 pi (negative: the outline runs clockwise).
double signed_area(const std::vector<Vec3>& outline);

//! How much longer than round the region inside a counter-clockwise outline
//! is: its diameter (the largest arc between two vertices, of at most
//! max_samples evenly spaced ones) over the diameter of a spherical cap of the
//! same area. 1 for a cap; a region more than 2 is a sliver.
double spherical_elongation(const std::vector<Vec3>& outline, std::size_t max_samples = 256);

//! True if the outline runs counter-clockwise around a region of at most 2 pi.
bool is_counter_clockwise(const std::vector<Vec3>& outline);

//! The outline in reverse order: same boundary, inside and outside swapped.
std::vector<Vec3> reversed(std::vector<Vec3> outline);

//! The outline without consecutive vertices (cyclically) closer than tol radians.
std::vector<Vec3> remove_near_duplicates(const std::vector<Vec3>& outline, double tol = 1e-9);

//! A centre c such that every vertex v has dot(c, v) >= margin and the region
//! lies on c's side (area below 2 pi), if one exists; then the region lies in
//! the open hemisphere around c.
std::optional<Vec3> hemisphere_centre(const std::vector<Vec3>& outline, double margin = 1e-3);
//! The same for an outline whose region's area is already known.
std::optional<Vec3> hemisphere_centre(const std::vector<Vec3>& outline, double margin, double area);

//! Point-in-polygon queries on one simple outline of any size: counts the
//! crossings of a path from a reference point of known side (the antipode of
//! a hemisphere centre when there is one), with a half-open rule at vertices.
class PolygonLocator {
 public:
  //! Prepares queries on outline, which must stay alive and unchanged.
  explicit PolygonLocator(const std::vector<Vec3>& outline);
  //! True if unit vector p lies in the region; on the boundary either way.
  bool contains(const Vec3& p) const;

 private:
  int crossings(const Vec3& s, const Vec3& t) const;
  const std::vector<Vec3>& outline_;
  Vec3 reference_;
  bool reference_inside_ = false;
};

//! True if unit vector p lies in the region of the simple outline (any size).
//! Points on or within rounding of the boundary may go either way.
bool polygon_contains(const std::vector<Vec3>& outline, const Vec3& p);

//! A point well inside the region: the candidate farthest from the boundary.
Vec3 interior_point(const std::vector<Vec3>& outline);

//! Which side of a closed curve to keep.
enum class CurveSide { kInside, kOutside };

//! Result of clipping a polygon by a closed curve.
struct ClipResult {
  enum class Status { kOk, kDegenerate, kHole };
  Status status = Status::kOk;            //!< kHole: the result is an annulus, not a polygon
  std::vector<std::vector<Vec3>> pieces;  //!< simple CCW outlines, empty if nothing is left
  int crossings = 0;                      //!< transversal crossings of the two boundaries
};

//! The intersection of the region of a simple polygon with the inside (left)
//! or outside (right) of a simple closed curve, as separate simple polygons.
//! Crossings are computed exactly on the sphere (no projection); touching,
//! tangent or near-duplicate configurations give kDegenerate instead of a guess.
ClipResult clip_to_curve(const std::vector<Vec3>& polygon, const std::vector<Vec3>& curve,
                         CurveSide side, const SphericalTolerance& tol = {});

//! The two halves of a polygon split by a closed curve that crosses its
//! boundary exactly twice: inside (left of the curve) and outside.
struct PolygonSplit {
  std::vector<Vec3> inside, outside;
  //! The two crossing points and, for each, the polygon edge index it lies on.
  Vec3 crossing[2];
  int polygon_edge[2] = {0, 0};
};

//! Split the polygon by the curve into two simple polygons, or nothing when
//! the curve misses it, crosses it more than twice, or touches it (degenerate).
//! Only the part of the curve inside the polygon must be simple.
std::optional<PolygonSplit> split_by_curve(const std::vector<Vec3>& polygon,
                                           const std::vector<Vec3>& curve,
                                           const SphericalTolerance& tol = {});

}  // namespace sherd
