#pragma once

#include <string>
#include <vector>

#include "sherd/mesh/mesh.h"
#include "sherd/puzzle/magnets.h"

namespace sherd {

//! Significant digits of hole and engraving numbers: a piece's hole and the
//! core's hole on the same axis must meet.
inline constexpr int kHoleDigits = 11;

//! The name params.scad gives the magnet hole radius.
inline constexpr const char* kMagnetHoleRadius = "magnet_hole_r";

//! OpenSCAD literal of blind holes: [[axis, r0, r1, radius, origin], ...]; a radius
//! equal to `named_radius` is written as `radius_name` when that is not empty.
std::string holes_scad(const std::vector<HoleCylinder>& holes, const std::string& radius_name = "",
                       double named_radius = 0);

//! OpenSCAD literal of the paper construction's holes: [[axis, radius, offset, length], ...].
std::string paper_holes_scad(const std::vector<PaperHole>& holes);

//! OpenSCAD literal [[points, faces], ...] of closed outward-oriented meshes,
//! faces reversed (OpenSCAD wants them clockwise seen from outside).
std::string solids_scad(const std::vector<TriMesh>& solids, int digits = 11);

}  // namespace sherd
