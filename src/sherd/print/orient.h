#pragma once

#include <functional>
#include <vector>

#include "sherd/base/vec3.h"
#include "sherd/mesh/bed_fit.h"
#include "sherd/mesh/mesh.h"

namespace sherd {

//! What makes one way of laying a part on the bed better than another.
struct OrientOptions {
  double overhang_deg =
      45.0;  //!< a face tilted more than this from vertical, facing down, needs support
  double bed_contact = 0.3;  //!< faces this close to the bed (mm) rest on it and need none
  //! Among orientations whose overhang is within this fraction of the least,
  //! the one with the least outer (painted) face on supports wins.
  double outer_slack = 0.15;
  int hull_candidates = 48;  //!< the largest faces of the convex hull tried as the face down
  //! A part resting on less than this (mm²) may tip over or come loose: such
  //! orientations are used only when no other one fits.
  double min_contact = 150;
};

//! Support measures of one orientation (areas in mm²).
struct Overhang {
  double area = 0;        //!< faces that need support
  double outer_area = 0;  //!< the part of `area` on the outer face
  double contact = 0;     //!< faces resting on the bed
  double height = 0;      //!< height above the bed
};

//! The orientation chosen for a part: rotate by `rotation`, then the part
//! rests on z = 0 (see place_on_bed).
struct Orientation {
  Mat3 rotation;
  Vec3 down;             //!< the direction of the original part that now points down
  Overhang overhang;     //!< in the chosen orientation
  Overhang as_modelled;  //!< with the identity rotation, for comparison
  int candidates = 0;    //!< orientations tried
};

//! Rotation by `angle` radians about Z.
Mat3 rotation_z(double angle);

//! Support measures of `mesh` rotated by `r`. `outer` flags the triangles of
//! the outer face (may be empty: no outer face).
Overhang measure_overhang(const TriMesh& mesh, const Mat3& r, const std::vector<bool>& outer,
                          const OrientOptions& opt);

//! How much too large a part is in one orientation (rotation): <= 1 fits the bed.
using Misfit = std::function<double(const Mat3&)>;

//! Picks the orientation with the least support, keeping the outer face off
//! the supports when that costs at most opt.outer_slack more support, among
//! those that fit (`misfit` <= 1; null: all) and rest on opt.min_contact. Throws GeometryError when
//! none fits, with the least misfit found.
Orientation choose_orientation(const TriMesh& mesh, const std::vector<bool>& outer,
                               const std::vector<Vec3>& extra, const OrientOptions& opt,
                               const Misfit& misfit = nullptr);

//! The mesh rotated by `r` and moved so that its box starts at the origin.
TriMesh place_on_bed(const TriMesh& mesh, const Mat3& r);

}  // namespace sherd
