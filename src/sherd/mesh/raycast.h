#pragma once

#include <cstdint>
#include <vector>

#include "sherd/mesh/measure.h"
#include "sherd/mesh/mesh.h"

namespace sherd {

//! Bounding volume hierarchy over a mesh's triangles (midpoint split, up to 4
//! triangles a leaf). Keeps its own copy of the triangles, so it does not
//! depend on the mesh's lifetime.
struct Bvh {
  struct Node {
    Vec3 lo, hi;  //!< box of everything below
    std::uint32_t
        first;  //!< leaf: first entry in tris; inner: index of the left child (right = left + 1)
    std::uint32_t count;  //!< leaf: number of triangles; 0 for inner nodes
  };
  struct Tri {
    Vec3 a, b, c;
  };
  std::vector<Node> nodes;         //!< nodes[0] is the root
  std::vector<Tri> tris;           //!< triangles in leaf order
  std::vector<std::uint32_t> ids;  //!< original triangle index of each entry in tris
  bool empty() const { return tris.empty(); }
  //! Box of the whole mesh.
  Box bounds() const;
};

//! Builds the hierarchy; O(n log n), about half a second for 1.3 M triangles.
Bvh build_bvh(const TriMesh& mesh);

//! Distances t > 0 at which origin + t * dir meets a triangle, sorted; dir need
//! not be unit (t is then in units of |dir|). A ray through a shared edge can
//! report the same t twice.
std::vector<double> ray_hits(const Bvh& bvh, Vec3 origin, Vec3 dir);

//! The smallest t > 0 of ray_hits (infinity when the ray meets nothing),
//! found without visiting the boxes beyond it.
double first_hit(const Bvh& bvh, Vec3 origin, Vec3 dir);

//! Sorted t of every point where the whole line origin + t dir (t of either
//! sign, |t| < 1e4 |dir|) meets a triangle, hits closer than 1e-7 merged (a
//! line through a shared edge). Entries and exits alternate on a closed mesh.
std::vector<double> line_hits(const Bvh& bvh, Vec3 origin, Vec3 dir);

//! line_hits for t > 0 only when origin_outside (the caller knows origin lies
//! outside the closed mesh, so the hits beyond it still alternate): half the
//! ray, and none of the artefact's far side. Else line_hits.
std::vector<double> line_hits_beyond(const Bvh& bvh, Vec3 origin, Vec3 dir, bool origin_outside);

//! Whether every point within radius of O lies outside the closed mesh.
bool clear_around_origin(const Bvh& bvh, double radius);

//! How far O is from the closed mesh when it lies outside it (the largest
//! radius clear_around_origin accepts), or -1 when O lies inside. One query
//! for many clear_around_origin questions about the same mesh.
double clearance_at_origin(const Bvh& bvh);

//! The triangles that any line parallel to dir within radius of the ray
//! origin + t dir (t > 0) may meet, as a hierarchy of their own: a ray or line
//! cast in it along dir from such a start gives exactly the hits it gives in
//! bvh, for a fraction of the walk when many neighbouring lines are cast.
Bvh near_ray(const Bvh& bvh, Vec3 origin, Vec3 dir, double radius);

//! Whether p lies inside the closed mesh: crossing parity along several fixed
//! directions, decided by majority, so one ray grazing an edge does not decide.
bool is_inside(const Bvh& bvh, Vec3 p);

//! The share of `samples` directions (spread evenly over the sphere) in
//! which a ray from p meets the mesh: 1 when p lies inside a closed solid or
//! its cavity, less by what an open mouth lets through, at most about 0.5
//! when p lies outside a convex-ish solid.
double enclosure(const Bvh& bvh, Vec3 p, int samples = 2000);

//! Unsigned distance from p to the nearest point of any triangle.
double distance_to_surface(const Bvh& bvh, Vec3 p);

//! Nearest point of triangle abc to p.
Vec3 closest_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c);

//! Least distance between the segments pq and rs (Ericson, Real-Time Collision Detection
//! 5.1.9); a segment may be a point.
double segment_distance(const Vec3& p, const Vec3& q, const Vec3& r, const Vec3& s);

//! Nearest point of the surface to p.
Vec3 closest_point(const Bvh& bvh, Vec3 p);

//! The interior point (approximately) farthest from the surface: candidates on
//! the interior intervals of a grid of axis-parallel lines, refined by a
//! pattern search. Used to suggest a sphere centre inside the solid. Returns
//! the bounding-box centre when no interior point is found (an open mesh).
Vec3 farthest_interior_point(const TriMesh& mesh, const Bvh& bvh);

}  // namespace sherd
