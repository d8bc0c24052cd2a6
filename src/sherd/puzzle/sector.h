#pragma once

#include <array>
#include <vector>

#include "sherd/base/vec3.h"
#include "sherd/mesh/mesh.h"

namespace sherd {

//! How a fragment outline becomes a sector polyhedron.
struct SectorOptions {
  double r_near = 1.0;           //!< near cap radius (must lie inside the core)
  double r_far = 0;              //!< far cap radius; 0 = must be set (see far_radius_for)
  double max_cap_edge_deg = 15;  //!< longest interior cap edge, in degrees of arc
  double kerf = 0;               //!< gap between neighbouring pieces, in mm
};

//! A triangulated spherical cap over a fragment outline, and its two radii.
struct SectorGeometry {
  //! Unit vectors: the outline first (same order), then Steiner points.
  std::vector<Vec3> cap_directions;
  //! Counter-clockwise seen from outside; indices into cap_directions.
  std::vector<std::array<int, 3>> cap_triangles;
  int outline_size = 0;  //!< how many of cap_directions form the outline
  double r_near = 0, r_far = 0;
};

//! Triangulates the spherical polygon `outline` (simple, counter-clockwise seen
//! from outside, edges shorter than a half circle) without splitting its edges,
//! adding interior Steiner points until interior edges are at most
//! max_cap_edge_deg long where that can be done. Throws GeometryError.
SectorGeometry sector_geometry(const std::vector<Vec3>& outline, const SectorOptions& opt);

//! Smallest distance from O of the planes of the flat cap triangles, at unit radius.
double min_cap_plane_distance(const SectorGeometry& geometry);

//! A far radius at which every flat far-cap triangle lies beyond artefact_radius
//! (with 1 % to spare).
double far_radius_for(const SectorGeometry& geometry, double artefact_radius);

//! The sector as a closed, outward-oriented polyhedron: near cap (reversed) at
//! r_near, far cap at r_far, one planar quad (two triangles) per outline edge.
TriMesh sector_mesh(const SectorGeometry& geometry);

//! Exact volume of sector_mesh(geometry), from the cap triangulation.
double sector_mesh_volume(const SectorGeometry& geometry);

//! One kerf slab per outline edge: the edge's wall quad thickened by kerf/2 on
//! each side along the wall plane's normal, from r_near/2 to 1.05 r_far. Its
//! ends are the planes through the radial corner lines perpendicular to the
//! wall, so a slab never notches the piece at a reflex corner. Corners are
//! indexed like a unit cube, x + 2y + 4z: x radial (near, far), y along the
//! edge (start, end), z across the wall (-kerf/2, +kerf/2).
std::vector<std::array<Vec3, 8>> kerf_slabs(const std::vector<Vec3>& outline, double r_near,
                                            double r_far, double kerf);

//! One prism (2 * sides points: near ring, then far ring, both counter-clockwise
//! seen from far out along the axis) around the radial line of every reflex
//! outline vertex, circumscribing a cylinder of radius kerf/2, so the gap stays
//! kerf/2 from the fracture surface around the corners too.
std::vector<std::vector<Vec3>> kerf_posts(const std::vector<Vec3>& outline, double r_near,
                                          double r_far, double kerf, int sides = 12);

//! Closed, outward-oriented TriMesh of a kerf slab (12 triangles).
TriMesh slab_mesh(const std::array<Vec3, 8>& slab);

}  // namespace sherd
