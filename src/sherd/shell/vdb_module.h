#pragma once
// The interface of the OpenVDB module (libsherd_vdb.so), which sherd loads
// with dlopen the first time a scan is solidified: linking OpenVDB into sherd
// itself cost every sherd command about 60 ms of dynamic linking, solidify or
// not. Both sides are built together, so C++ types cross the boundary; no
// exception does (the module reports errors in *error).

#include <string>
#include <vector>

#include "sherd/mesh/mesh.h"

namespace sherd {

//! Signed distance of `mesh` on a grid of `voxel` mm (interior band of `band`
//! voxels), meshed at each isovalue into out[i] in OpenVDB's winding; the most
//! negative distance seen goes to *most_negative. False, with *error, on failure.
using VdbLevelSets = bool (*)(const TriMesh* mesh, double voxel, float band, const double* isovalues,
                              std::size_t levels, double adaptivity, std::vector<TriMesh>* out,
                              double* most_negative, std::string* error);

//! The symbol the module exports.
inline constexpr const char* kVdbLevelSetsSymbol = "sherd_vdb_level_sets";

}  // namespace sherd
