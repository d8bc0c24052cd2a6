#pragma once

#include <cstddef>
#include <vector>

#include "sherd/mesh/mesh.h"

namespace sherd {

//! How to mesh the side of an object that a single view of points saw.
struct OpenPointsOptions {
  double edge_factor = 4;    //!< longest triangle edge first tried, in point spacings
  double edge_growth = 1.5;  //!< factor between tries while the largest part is short of one_share
  double max_edge = 0;       //!< longest edge ever allowed, in the points' units (0: edge_factor)
  double one_share = 0.9;    //!< share of the area in the largest part that stops the growth
};

//! One open sheet through points that do not enclose a solid (a partial view), or nothing.
struct OpenPointsSurface {
  TriMesh mesh;              //!< the largest part, vertices the points themselves; empty if none
  double kept_share = 0;     //!< its share of the area of every part meshed
  double area = 0;           //!< its area
  std::size_t parts = 0;     //!< parts meshed
  double max_edge = 0;       //!< the edge bound that made it
  std::size_t boundary = 0;  //!< its boundary edges
};

//! The surface the points sample, left open where they stop: CGAL's advancing front
//! (Delaunay facets added from the smallest, keeping an oriented manifold) with no triangle
//! edge longer than edge_factor spacings, so that gaps wider than that stay open. When its
//! largest part holds less than one_share of the area (a view's depth steps part it), the
//! points are also meshed as height fields along two guesses at a single view's camera axis,
//! the edge bound grown to max_edge while the share stays short; the try whose largest part
//! holds the most points gives that part. `spacing` is point_spacing().
OpenPointsSurface open_surface_from_points(const std::vector<Vec3>& points, double spacing,
                                           const OpenPointsOptions& opt = {});

}  // namespace sherd
