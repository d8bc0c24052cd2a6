#pragma once

#include <cstddef>
#include <vector>

#include "sherd/mesh/mesh.h"

namespace sherd {

//! Median distance from a point to its nearest other point (exact duplicates
//! skipped), over an even sample of at most `sample` points; 0 for fewer than two
//! distinct points. A hash grid, not all pairs.
double point_spacing(const std::vector<Vec3>& points, std::size_t sample = 2000);

//! How to reconstruct a closed surface from points on it.
struct PointsSurfaceOptions {
  double voxel = 1;            //!< level-set voxel, in the points' units
  double radius_factor = 2.5;  //!< first ball radius, in point spacings
  double radius_growth = 1.5;  //!< factor between tries while the balls enclose nothing
  double max_radius = 0;       //!< largest ball radius tried (0: no limit but the size)
  std::size_t min_points = 1000;
};

//! Why no surface came out.
//! TooSparse: the first balls were already the largest; OpenGap: dense points around a hole
//! (a part the scanner did not see) wider than the largest balls close.
enum class PointsFailure { None, TooFew, TooSparse, OpenGap, ManyParts };

//! A closed surface through the points, or why there is none.
struct PointsSurface {
  TriMesh mesh;  //!< closed, oriented outward, one part; empty on failure
  PointsFailure failure = PointsFailure::None;
  std::size_t points = 0;  //!< points read
  double spacing = 0;      //!< point_spacing()
  double radius = 0;       //!< the ball radius that closed the surface (the last tried on failure)
  double kept_share = 1;   //!< the kept part's share of the enclosed volume
};

//! The closed surface of the solid the points sample: balls of a radius grown
//! from radius_factor spacings (by radius_growth while they enclose no
//! cavity: a gap or a scanner's shadow) to max_radius, rasterised into a level
//! set (OpenVDB), the cavity filled, then eroded by the same radius: a
//! morphological closing of the solid. Keeps the largest part; fails with
//! ManyParts when it holds less than half the volume.
PointsSurface surface_from_points(const std::vector<Vec3>& points, const PointsSurfaceOptions& opt);

}  // namespace sherd
