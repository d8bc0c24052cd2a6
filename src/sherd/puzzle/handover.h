#pragma once

#include <optional>
#include <string>
#include <vector>

#include "sherd/base/vec3.h"
#include "sherd/mesh/mesh.h"
#include "sherd/mesh/raycast.h"
#include "sherd/puzzle/magnets.h"
#include "sherd/puzzle/sector.h"

namespace sherd {

// A loose part of a piece: material of its sector that no material of the
// piece's main body touches (a slice of a leg or a tail that the sector's cone
// crosses far from the leg's root). It goes to the neighbouring piece it
// touches across a fracture wall (pattern.adopt), so no piece is in two parts.
//
// The part is described by a box: the sector from r0 to r1 over a small convex
// outline (counter-clockwise seen from outside) around the part's directions
// (or boxes over the columns of a quadtree on its directions).
// The donor piece is its sector's material minus the box; the receiving piece
// adds the donor sector's material inside the box. The two are the same solid,
// so the pieces still partition the shell exactly.
struct HandoverBox {
  std::vector<Vec3> outline;  //!< unit vectors, counter-clockwise seen from outside, convex
  double r0 = 0, r1 = 0;      //!< radii, mm from O
};
struct Handover {
  int from = 0, to = 0;  //!< indices into the plan's pieces (donor, receiver)
  //! One box, or several over the columns of a quadtree on a part that runs close to the main
  //! body; the part handed over is the donor's material in their union.
  std::vector<HandoverBox> boxes;
  double volume = 0;  //!< the loose part's volume, mm³ (as rendered)
  //! When no boxes can hold the part (it lies within a box margin of the rest of its piece,
  //! beside it as seen from O): an STL of the part itself grown by kRegionGrowth, a path in
  //! the output folder; the part handed over is the donor's material inside it. Empty: boxes.
  std::string region;
  TriMesh region_mesh;  //!< that grown part, for the caller to write to `region` (not in the plan)
};

//! Longest cap edge of a handover box's triangulation, degrees (its SectorOptions).
inline constexpr double kHandoverCapEdgeDeg = 15;
//! How far a box reaches beyond the part it holds, and the spacing of the samples
//! that test it against the rest of the piece, mm; the most boxes for one part.
inline constexpr double kBoxMargin = 0.4, kSampleSpacing = 0.4;
inline constexpr std::size_t kMaxBoxes = 400;
//! A region's growth beyond the part, mm: kRegionGrowth, or a third of the gap between the
//! part and the rest of its piece when that is narrower (a leg pressed against the body), but
//! not under kMinRegionGrowth (some hundred float steps of an STL at 500 mm): a part closer
//! than three times that to the rest stays.
inline constexpr double kRegionGrowth = 0.01, kMinRegionGrowth = 0.002;

//! The least distance from the triangles of `other` that meet the box [lo, hi] to the
//! surface in `to` (two separate parts of a solid: no triangle of one crosses the other's),
//! or `cap` when that is less.
double surface_gap(const Bvh& to, const TriMesh& other, const Vec3& lo, const Vec3& hi, double cap);

//! The most a grown vertex moves, in growths: a knife edge of the part down to about 2.3
//! degrees (where a fracture wall grazes the surface) moves its tip that much farther.
inline constexpr double kMaxLean = 50;

//! `part` (closed, oriented) with every vertex moved out so that every face moves `by` mm at
//! least (a vertex on a sharp edge farther, at most kMaxLean times `by`), or nothing when a
//! vertex would have to move farther or has no face.
std::optional<TriMesh> grown_part(const TriMesh& part, double by);

//! The handovers that make each rendered piece one part. `outlines[i]` is
//! piece i's fragment outline (counter-clockwise), `pieces[i]` its rendered
//! mesh (O = origin; empty: not rendered). Parts under `min_volume` mm³ are
//! left alone (render drops them). A loose part is given to the piece whose
//! wall it shares over the largest area; parts that touch no neighbour's wall,
//! stay, with a line in `notes`. A part that boxes cannot cut from the rest of the piece
//! goes in a region (Handover::region_mesh) when the rest lies clear of the grown part.
//! Pieces i with may_give[i] false (when given) keep their loose parts silently.
std::vector<Handover> find_handovers(const std::vector<std::vector<Vec3>>& outlines,
                                     const std::vector<TriMesh>& pieces, double min_volume,
                                     std::vector<std::string>* notes = nullptr,
                                     const std::vector<bool>& may_give = {});

//! A box as a sector geometry (its outline triangulated as find_handovers did).
SectorGeometry box_geometry(const HandoverBox& box);

//! Whether unit-or-not direction d lies in the cone over a convex outline.
bool in_convex_cone(const std::vector<Vec3>& outline, const Vec3& d);

//! Whether magnet m's hole opens into the part h hands over: its centre on the
//! inner face, or a point of its rim there, lies in one of h's boxes (or, for a
//! part in its own surface, h.region_mesh, 0.5 mm into the material). Such a
//! magnet would leave with the part (or be cut in two by its box).
//! `region`: h.region_mesh's BVH when the caller tests several magnets (built here if null).
bool hands_over_magnet(const Handover& h, const Magnet& m, const Bvh* region = nullptr);

}  // namespace sherd
