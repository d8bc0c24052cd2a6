#pragma once

#include <string>

#include "sherd/viewer/scene.h"

namespace sherd {

//! The scene as a binary glTF 2.0 file (the bytes of puzzle.glb), written by
//! assimp's glTF 2 exporter: one node per part, named as its STL (piece_01 ...,
//! core or core_section_N under a node "core"), each with its own material in
//! the part's colour, meshes in the puzzle frame in millimetres. The root
//! node "puzzle" turns that frame into glTF's (y up, metres), so any viewer
//! shows the artefact upright at its real size. Every part node carries
//! `extras` (kind, number, base, magnets, stl), which assimp 5.2 does not
//! export: they are added to the file's JSON chunk afterwards.
std::string glb_bytes(const ViewerScene& scene);

}  // namespace sherd
