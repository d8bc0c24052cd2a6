#pragma once

#include <filesystem>
#include <vector>

#include "sherd/base/vec3.h"

namespace sherd {

//! The points of a file that holds points and no faces (a point cloud): OFF,
//! PLY (ascii or binary), OBJ `v` lines, or XYZ/PTS/TXT text with x y z first
//! on each line. Attributes (normals, colours) are ignored and points with NaN
//! or infinite coordinates dropped. Empty when the file holds faces or is of
//! another kind (read_mesh reads those); throws InputError for a corrupt header.
std::vector<Vec3> read_points(const std::filesystem::path& path);

}  // namespace sherd
