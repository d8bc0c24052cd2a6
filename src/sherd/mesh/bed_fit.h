#pragma once

#include <vector>

#include "sherd/base/vec3.h"

namespace sherd {

// Whether a printed part fits a printer's bed, as `sherd print` lays it: down on one of a few
// candidate faces, then turned about the vertical to its least-area footprint. Shared by print
// (which picks among the orientations that fit), verify and the search (which reject a part
// that fits in none).

//! A printer's build volume, mm.
struct Bed {
  double x = 250, y = 210, z = 210;
};

//! The smallest rectangle around a part's footprint (its vertices seen from above).
struct Footprint {
  double angle = 0;  //!< rotation about Z (radians) that makes the rectangle axis-aligned
  double width = 0;  //!< along X after that rotation (the longer side)
  double depth = 0;  //!< along Y
};

//! Least-area bounding rectangle of the XY projection of `points` (each edge
//! of their 2D convex hull tried as a side), turned so that width >= depth.
Footprint min_area_footprint(const std::vector<Vec3>& points);

//! A rotation that takes unit vector `d` to -Z (the least rotation doing so).
Mat3 rotation_down(const Vec3& d);

//! The vertices of the convex hull of `points` (all of them when Qhull cannot build it:
//! a flat or tiny part): the same footprints and heights, for fewer points.
std::vector<Vec3> hull_vertices(const std::vector<Vec3>& points);

//! The candidate down directions: ±x, ±y, ±z, the normals of the largest
//! faces of the convex hull of `points`, and `extra` (e.g. a piece's radial direction).
std::vector<Vec3> candidate_directions(const std::vector<Vec3>& points,
                                       const std::vector<Vec3>& extra, int hull_faces);

//! How much too large `points` rotated by `r` are for `bed` with `margin` around them on the
//! plate (the footprint either way round, the height up to bed.z): <= 1 fits.
double bed_misfit(const std::vector<Vec3>& points, const Mat3& r, const Bed& bed, double margin);

//! The orientation that fits the bed best.
struct BedFit {
  double misfit = 0;                        //!< bed_misfit there: <= 1 fits
  double width = 0, depth = 0, height = 0;  //!< footprint (width >= depth) and height, mm
  Vec3 down;                                //!< the part's direction that points down
};

//! The least bed_misfit over the orientations `sherd print` tries (candidate_directions with
//! `extra` and `hull_faces`): a part fits the bed when its misfit is at most 1.
BedFit best_bed_fit(const std::vector<Vec3>& points, const std::vector<Vec3>& extra, const Bed& bed,
                    double margin, int hull_faces = 48);

//! The longest segment that fits `bed` with `margin` around it on the plate: its diagonal.
//! A part holding a longer one fits in no orientation.
double longest_on_bed(const Bed& bed, double margin);

//! The directions `sherd print` adds for a piece: along and against its vertices' centroid
//! from O (none when that is O).
std::vector<Vec3> radial_directions(const std::vector<Vec3>& points);

}  // namespace sherd
