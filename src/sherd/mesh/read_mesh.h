#pragma once

#include <filesystem>

#include "sherd/mesh/mesh.h"
#include "sherd/mesh/weld.h"

namespace sherd {

//! Reads a triangle mesh (STL ascii/binary, OBJ, PLY, OFF, glTF/glb and other
//! formats assimp knows), triangulates polygons, applies node transforms and
//! welds vertices by exact position. Throws InputError for a missing,
//! unreadable or corrupt file and for a file without triangles.
TriMesh read_mesh(const std::filesystem::path& path, WeldStats* stats = nullptr);

//! Writes binary STL atomically (a temporary file in the same folder, then a
//! rename), so readers never see half a file. Throws OutputError.
void write_stl(const TriMesh& mesh, const std::filesystem::path& path);

}  // namespace sherd
