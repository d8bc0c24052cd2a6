#pragma once

#include <optional>
#include <string>
#include <vector>

#include "sherd/base/vec3.h"
#include "sherd/mesh/mesh.h"
#include "sherd/mesh/raycast.h"

namespace sherd {

//! A plane a part is cut at: what lies on the side `normal` points to is cut away.
struct CutPlane {
  Vec3 point;   //!< a point of the plane
  Vec3 normal;  //!< unit normal, pointing to the side cut away
};

//! Disc magnets in blind holes: sizes, clearances, where holes may go, how many.
struct MagnetOptions {
  double diameter = 6, height = 4;  //!< the magnet, mm (paper: N52 disc, 6 x 4)
  double diameter_clearance = 0.2;  //!< hole diameter = diameter + this
  double depth_clearance =
      0.3;  //!< hole depth = height + this, below the deepest face point over the disc
  double edge_margin = 4;    //!< least distance of a hole from a fracture edge (plus kerf/2), mm
  double skin = 1.5;         //!< least material beyond a hole's bottom (and around core holes), mm
  int k_min = 1, k_max = 4;  //!< magnets per piece
  //! mm² of inner face per extra magnet: k = clamp(k_min + floor(area / area_per_magnet), k_min,
  //! k_max), area = the fragment's solid angle times the median inner-face radius squared.
  double area_per_magnet = 2500;
  bool paper_construction = false;  //!< emit the paper's cylinder-intersect-translate holes instead
  double clearance = 0.5;  //!< gap between piece inner face and core, when there is no core mesh
  double overshoot = 1;    //!< holes start this far outside the face, so they open cleanly, mm
  double grid_step = 1.5;  //!< candidate spacing on the inner face, mm
  int sides = 32;          //!< sides of the hole prism (it circumscribes the hole circle)
  double spindle_diameter = 20;  //!< core holes keep skin from this hole along z; 0 = none
  int sections = 4;  //!< core holes keep skin from the cut planes at 360 k / sections deg; 0 = none
  //! The plane the core is cut at (an open vessel's mouth): core holes keep skin below it.
  std::optional<CutPlane> core_cut;
};

//! One magnet pair: a piece hole and a core hole on the same radial line.
//! The hole axis runs along the piece's inner face normal through the face point
//! P = piece_face_r * direction, so that the magnet sits at the same depth below
//! the face all round its rim; axial coordinates t on it are P + (t - piece_face_r) axis.
struct Magnet {
  Vec3 direction;           //!< unit vector from O to the face point P
  Vec3 axis;                //!< unit hole axis through P, away from O; {0,0,0} = direction
  double piece_face_r = 0;  //!< |P|: where the ray from O meets the piece's inner face, mm
  double core_face_r = 0;   //!< axial coordinate where the hole axis meets the core's outer face
  double hole_depth = 0;    //!< piece hole depth from P along the axis
  double hole_diameter = 0;
  double core_hole_depth = 0;  //!< core hole depth from core_face_r inwards
  double face_unevenness = 0;  //!< mm: range of the inner face over the hole disc, along the axis
  double edge_distance = 0;    //!< least distance of the hole rim from a fracture wall, mm
  double skin = 0;             //!< least material beyond the piece hole's bottom, mm
};

//! Magnets of one piece, and why fewer than planned (one line each).
struct MagnetPlacement {
  std::vector<Magnet> magnets;
  std::vector<std::string> problems;  //!< e.g. wall too thin, no room, point too near an edge
  int planned = 0;                    //!< k by the area rule
  double inner_area = 0;              //!< mm², the area the rule used
};

//! A hole as emitted: a prism around the line origin + t axis from t = r0 to
//! r1, circumscribing a circle of the given radius. origin is O for the kerf's
//! posts and the paper's radial holes.
struct HoleCylinder {
  Vec3 axis;
  double r0 = 0, r1 = 0, radius = 0;
  Vec3 origin{0, 0, 0};
};

//! The hole axis of m (its direction when none was set, as in old plans).
Vec3 hole_axis(const Magnet& m);

//! Least distance from the segment origin + t axis, t in [r0, r1], to the z axis.
double distance_to_z_axis(const HoleCylinder& h);

//! k for a piece whose inner face has `area` mm², by the documented rule.
int magnets_for_area(double area, const MagnetOptions& opt);

//! Places magnets on the fragment `outline` (CCW unit vectors): candidates on a
//! grid of directions, kept when the hole stays edge_margin + kerf/2 from every
//! fracture wall, the shell leaves skin beyond its bottom and the core hole has
//! room (clear of spindle and section cuts); the best-centred first, then
//! farthest-point sampling. `core` may be null: the core face is then at the
//! piece face minus opt.clearance. Throws ConfigError for bad options.
MagnetPlacement place_magnets(const std::vector<Vec3>& outline, const Bvh& shell, const Bvh* core,
                              const MagnetOptions& opt, double kerf);

//! Magnets at given points or directions (the paper's hand placement): every
//! point inside `outline` is checked like a candidate; each one that fails is
//! named in problems, never dropped silently. Points outside the outline are ignored.
MagnetPlacement magnets_at(const std::vector<Vec3>& points, const std::vector<Vec3>& outline,
                           const Bvh& shell, const Bvh* core, const MagnetOptions& opt,
                           double kerf);

//! Assigns each given point to the fragment containing it; a point in a base
//! piece becomes a problem of that piece's placement. One placement per outline.
std::vector<MagnetPlacement> magnets_from_points(const std::vector<Vec3>& points,
                                                 const std::vector<std::vector<Vec3>>& outlines,
                                                 const std::vector<int>& base_pieces,
                                                 const Bvh& shell, const Bvh* core,
                                                 const MagnetOptions& opt, double kerf);

//! Reads directions or points from a text file, three numbers a line (# comments). Throws
//! InputError.
std::vector<Vec3> read_magnet_points(const std::string& path);

//! The piece's hole: from just outside the inner face to hole_depth beyond piece_face_r.
HoleCylinder piece_hole(const Magnet& m, const MagnetOptions& opt);
//! The core's hole on the same axis: from core_hole_depth below core_face_r to just outside it.
HoleCylinder core_hole(const Magnet& m, const MagnetOptions& opt);

//! The prism corners exactly as puzzle.scad's magnet_hole builds them: ring at
//! r0, then ring at r1, each `sides` points.
std::vector<Vec3> hole_prism_points(const HoleCylinder& h, int sides);

//! Prism circumradius for a hole circle of radius r.
double prism_radius(double radius, int sides);

//! Least distance (mm) from point p to the fracture walls of outline (the
//! planar wedges through O and each edge).
double distance_to_walls(const std::vector<Vec3>& outline, const Vec3& p);

//! A hole by the paper's construction: the cylinder of `radius` from O along
//! `axis` (to `length` mm) intersected with the piece, moved `offset` mm towards
//! O, subtracted; offset = (wall thickness on the axis) - (hole depth).
struct PaperHole {
  Vec3 axis;
  double radius = 0, offset = 0, length = 0;
};

//! The paper construction's hole of every magnet, measured on the shell.
std::vector<PaperHole> paper_holes(const std::vector<Magnet>& magnets, const MagnetOptions& opt,
                                   const Bvh& shell);

}  // namespace sherd
