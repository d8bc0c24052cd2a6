#pragma once

#include <string>
#include <vector>

#include "sherd/mesh/mesh.h"
#include "sherd/puzzle/magnets.h"

namespace sherd {

//! OpenSCAD literal of blind holes: [[axis, r0, r1, radius], ...] (11 digits:
//! a piece's hole and the core's hole on the same axis must meet).
std::string holes_scad(const std::vector<HoleCylinder>& holes);

//! OpenSCAD literal of the paper construction's holes: [[axis, radius, offset, length], ...].
std::string paper_holes_scad(const std::vector<PaperHole>& holes);

//! OpenSCAD literal [[points, faces], ...] of closed outward-oriented meshes,
//! faces reversed (OpenSCAD wants them clockwise seen from outside).
std::string solids_scad(const std::vector<TriMesh>& solids, int digits = 11);

}  // namespace sherd
