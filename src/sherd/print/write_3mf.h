#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "sherd/base/vec3.h"
#include "sherd/mesh/mesh.h"

namespace sherd {

//! One object of a 3MF build: a mesh (already oriented) and where it lies.
struct PlateObject {
  std::string name;
  const TriMesh* mesh = nullptr;
  Vec3 offset;  //!< translation of the build item, mm
};

//! The 3MF core model (3D/3dmodel.model) of the objects, as XML text.
std::string model_xml(const std::vector<PlateObject>& objects, const std::string& title);

//! Writes a 3MF package (a zip of [Content_Types].xml, _rels/.rels and the
//! model) atomically; slicers open it with every part in place. Throws OutputError.
void write_3mf(const std::filesystem::path& path, const std::vector<PlateObject>& objects,
               const std::string& title);

}  // namespace sherd
