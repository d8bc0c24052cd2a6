#pragma once
// The interface of the OpenVDB module (libsherd_vdb.so), which sherd loads
// with dlopen the first time a scan is solidified: linking OpenVDB into sherd
// itself cost every sherd command about 60 ms of dynamic linking, solidify or
// not. Both sides are built together, so C++ types cross the boundary; no
// exception does (the module reports errors in *error).

#include <functional>
#include <string>
#include <vector>

#include "sherd/mesh/mesh.h"
#include "sherd/mesh/winding_band.h"

namespace sherd {

//! Signed distance of `mesh` on a grid of `voxel` mm (interior band of `band`
//! voxels, exterior band of `exterior_band`), meshed at each isovalue into out[i] in OpenVDB's
//! winding; the most negative distance seen goes to *most_negative. False, with *error, on failure.
using VdbLevelSets = bool (*)(const TriMesh* mesh, double voxel, float band, float exterior_band,
                              const double* isovalues, std::size_t levels, double adaptivity,
                              std::vector<TriMesh>* out, double* most_negative, std::string* error);

//! The symbol the module exports.
inline constexpr const char* kVdbLevelSetsSymbol = "sherd_vdb_level_sets";

//! Which points of a band lie inside (one char per point, written into the vector).
using BandSign = std::function<void(const std::vector<BandPoint>& band, std::vector<char>* inside)>;

//! The same, but the sign comes from `inside`, not from OpenVDB's flood fill:
//! the unsigned distance within `band` voxels of the triangles, negated at the
//! band points `inside` marks, then the sign flood-filled beyond the band. For
//! triangle soups whose inside a flood fill cannot find (gaps, overlapping
//! and self-intersecting parts), with a generalized winding number.
using VdbWindingLevelSets = bool (*)(const TriMesh* mesh, double voxel, float band,
                                     const BandSign* inside, const double* isovalues,
                                     std::size_t levels, double adaptivity,
                                     std::vector<TriMesh>* out, double* most_negative,
                                     std::string* error);
inline constexpr const char* kVdbWindingLevelSetsSymbol = "sherd_vdb_winding_level_sets";

//! The union of balls of `radius` mm around `points`, as a level set on a grid of `voxel` mm,
//! meshed at its zero level into *out in OpenVDB's winding (the outer surface and the walls of
//! any cavity the balls enclose). False, with *error, on failure.
using VdbBallUnion = bool (*)(const std::vector<Vec3>* points, double voxel, double radius,
                              TriMesh* out, std::string* error);
inline constexpr const char* kVdbBallUnionSymbol = "sherd_vdb_ball_union";

}  // namespace sherd
