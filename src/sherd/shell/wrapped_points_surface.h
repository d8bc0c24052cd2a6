#pragma once

#include <cstddef>
#include <vector>

#include "sherd/mesh/mesh.h"

namespace sherd {

//! How to wrap a cloud of points all round an object, with regions the scanner never saw,
//! into a closed surface. Lengths in point spacings unless said.
struct WrappedPointsOptions {
  double voxel = 1;            //!< level-set voxel of the surface, in the points' units
  double first_alpha = 0.25;   //!< the coarsest wrap's alpha (ball radius), of the box diagonal
  double last_alpha = 2;       //!< the finest wrap tried
  double offset = 0.3;         //!< how far outside the points the wrap passes
  double min_thickness = 1.5;  //!< volume / area a wrap must keep: below, a sheet (one view)
  double keep_volume = 0.6;    //!< share of the coarser wrap's volume a finer one must keep
  double fill_beyond = 0.5;    //!< unsampled: wrap faces further than this many alphas
  double max_bridged = 0.4;    //!< share of the area allowed further than 2 spacings from points
  double max_p95 = 3;          //!< 95th percentile of the points' distance to it allowed
  double max_facing = 0.8;     //!< share of the points allowed to face one way (a single view)
  int subdivisions = 2;        //!< Loop subdivisions that round the wrap's facets off
};

//! The surface the wrap gave, and how it lies on the points.
struct WrappedPointsSurface {
  TriMesh mesh;                //!< closed, outward, one part; empty when refused (see below)
  double alpha = 0;            //!< alpha of the wrap kept, in spacings (0: none was solid)
  std::size_t filled = 0;      //!< points added across the unsampled regions
  double thickness = 0;        //!< the kept wrap's volume / area, in spacings
  double bridged = 0;          //!< share of the surface's area further than 2 spacings from points
  double median_distance = 0;  //!< median distance of the points to the surface, in spacings
  double p95_distance = 0;     //!< its 95th percentile, in spacings
  double facing = 0;           //!< largest share of the points whose normals face one way
};

//! A closed surface around a sparse cloud of a whole object, whatever regions it leaves
//! unsampled: CGAL's 3D alpha wrap of the points, from a coarse alpha (first_alpha of the
//! box diagonal) down to last_alpha spacings, each finer wrap kept while it stays a solid (volume /
//! area at least min_thickness spacings, keep_volume of the coarser wrap's volume). A finer wrap
//! that falls into the object through an unsampled region is tried once more with points added on
//! the coarser wrap where it lies further than fill_beyond of the finer alpha from the points
//! (the region bridged as the coarse wrap spans it); once, the next fall ends the refining
//! (the wrap falls between the points themselves). The wrap kept is Loop-subdivided and
//! remeshed by its winding number at `voxel`, `offset` inward. Refused (empty mesh) when even
//! the coarsest wrap is a sheet (a single view, or a thin object), when more than
//! max_bridged of the surface lies away from the points, when it lies far from them (the 95th
//! percentile of their distances above max_p95), or when more than max_facing of the points
//! face one way (their normals on it within 90 degrees of their mean: a single view). `spacing` is
//! point_spacing().
WrappedPointsSurface wrapped_surface_from_points(const std::vector<Vec3>& points, double spacing,
                                                 const WrappedPointsOptions& opt = {});

}  // namespace sherd
