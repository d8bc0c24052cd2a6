#pragma once

#include <cstddef>
#include <vector>

#include "sherd/mesh/mesh.h"

namespace sherd {

//! How to mesh a sparse cloud of points around a whole object into a closed surface.
struct ClosedPointsOptions {
  double voxel = 1;        //!< level-set voxel of the closed surface, in the points' units
  double min_share = 0.9;  //!< share of the points the largest part must reach
  double max_hole = 12;    //!< widest hole allowed, in point spacings
  int subdivisions = 2;    //!< Loop subdivisions that round the facets off
};

//! A closed surface through a sparse cloud of a whole object, or what the try gave.
struct ClosedPointsSurface {
  TriMesh mesh;            //!< closed, outward, one part; empty when the points do not close
  std::size_t points = 0;  //!< points meshed
  std::size_t parts = 0;   //!< parts the advancing front made
  double point_share = 0;  //!< share of the points that are corners of its largest part
  double widest_hole = 0;  //!< the widest hole in that part (see below), in the points' units
  std::size_t holes = 0;   //!< holes in that part
};

//! The surface a cloud of points all round an object samples, closed: CGAL's advancing front
//! with its own bounds only (no edge bound: any spacing), whose largest part must hold
//! min_share of the points and no hole wider than max_hole spacings (the square root of the
//! area of a fan across it: a single view, or a cloud too sparse for its shape, leaves wide
//! ones); then its holes capped, Loop-subdivided (the facets of a sparse cloud rounded off;
//! the surface shrinks by a fraction of a spacing) and made a closed solid by its
//! generalized winding number at `voxel`. `spacing` is point_spacing().
ClosedPointsSurface closed_surface_from_points(const std::vector<Vec3>& points, double spacing,
                                               const ClosedPointsOptions& opt = {});

}  // namespace sherd
