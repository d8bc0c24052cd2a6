#include "sherd/viewer/write_glb.h"

#include <assimp/material.h>
#include <assimp/scene.h>
#include <fmt/format.h>

#include <algorithm>
#include <assimp/Exporter.hpp>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>

#include "sherd/base/errors.h"

namespace sherd {
namespace {

using nlohmann::json;

// "#rrggbb" in sRGB as glTF's linear base colour.
aiColor4D linear_colour(const std::string& hex) {
  auto channel = [&](std::size_t at) {
    const double s = std::stoi(hex.substr(at, 2), nullptr, 16) / 255.0;
    return static_cast<ai_real>(s <= 0.04045 ? s / 12.92 : std::pow((s + 0.055) / 1.055, 2.4));
  };
  if (hex.size() != 7 || hex[0] != '#') return aiColor4D(0.8f, 0.8f, 0.8f, 1);
  return aiColor4D(channel(1), channel(3), channel(5), 1);
}

aiMesh* to_ai_mesh(const ViewerPart& part, unsigned material) {
  auto* m = new aiMesh();
  m->mName = part.name;
  m->mMaterialIndex = material;
  m->mPrimitiveTypes = aiPrimitiveType_TRIANGLE;
  m->mNumVertices = static_cast<unsigned>(part.mesh.vertices.size());
  m->mVertices = new aiVector3D[m->mNumVertices];
  for (unsigned i = 0; i < m->mNumVertices; ++i) {
    const Vec3& v = part.mesh.vertices[i];
    m->mVertices[i] =
        aiVector3D(static_cast<ai_real>(v.x), static_cast<ai_real>(v.y), static_cast<ai_real>(v.z));
  }
  m->mNumFaces = static_cast<unsigned>(part.mesh.triangles.size());
  m->mFaces = new aiFace[m->mNumFaces];
  for (unsigned i = 0; i < m->mNumFaces; ++i) {
    aiFace& f = m->mFaces[i];
    f.mNumIndices = 3;
    f.mIndices = new unsigned[3];
    for (int k = 0; k < 3; ++k) f.mIndices[k] = part.mesh.triangles[i][static_cast<std::size_t>(k)];
  }
  return m;
}

aiNode* add_child(aiNode* parent, aiNode* child) {
  child->mParent = parent;
  aiNode** children = new aiNode*[parent->mNumChildren + 1];
  for (unsigned i = 0; i < parent->mNumChildren; ++i) children[i] = parent->mChildren[i];
  children[parent->mNumChildren] = child;
  delete[] parent->mChildren;
  parent->mChildren = children;
  ++parent->mNumChildren;
  return child;
}

json extras_of(const ViewerPart& p) {
  json mags = json::array();
  for (const ViewerMagnet& m : p.magnets)
    mags.push_back({{"position_mm", {m.position.x, m.position.y, m.position.z}},
                    {"direction", {m.direction.x, m.direction.y, m.direction.z}},
                    {"face_out", "north"}});
  json e = {{"kind", p.kind}, {"stl", p.stl}, {"colour", p.colour}};
  if (p.kind == "piece") {
    e["number"] = p.number;
    e["index"] = p.index;
    e["base"] = p.base;
    e["magnets"] = mags;
  }
  e["triangles_printed"] = p.full_triangles;
  e["triangles_shown"] = p.mesh.triangles.size();
  return e;
}

// The GLB container: a 12-byte header, then chunks of (length, type, bytes).
struct Glb {
  std::string json_text, bin;
};

Glb split_glb(const std::string& bytes) {
  auto u32 = [&](std::size_t at) {
    std::uint32_t v = 0;
    std::memcpy(&v, bytes.data() + at, 4);
    return v;
  };
  if (bytes.size() < 20 || bytes.compare(0, 4, "glTF") != 0)
    throw Error("assimp's glTF 2 exporter returned no GLB (internal error)");
  Glb g;
  for (std::size_t at = 12; at + 8 <= bytes.size();) {
    const std::uint32_t len = u32(at), type = u32(at + 4);
    if (at + 8 + len > bytes.size()) break;
    const std::string chunk = bytes.substr(at + 8, len);
    if (type == 0x4E4F534Au) g.json_text = chunk;  // "JSON"
    if (type == 0x004E4942u) g.bin = chunk;        // "BIN\0"
    at += 8 + len;
  }
  return g;
}

std::string join_glb(const Glb& g) {
  std::string js = g.json_text, bin = g.bin;
  while (js.size() % 4) js += ' ';
  while (bin.size() % 4) bin += '\0';
  auto u32 = [](std::uint32_t v) { return std::string(reinterpret_cast<const char*>(&v), 4); };
  const auto total =
      static_cast<std::uint32_t>(12 + 8 + js.size() + (bin.empty() ? 0 : 8 + bin.size()));
  std::string out = "glTF" + u32(2) + u32(total);
  out += u32(static_cast<std::uint32_t>(js.size())) + u32(0x4E4F534Au) + js;
  if (!bin.empty()) out += u32(static_cast<std::uint32_t>(bin.size())) + u32(0x004E4942u) + bin;
  return out;
}

}  // namespace

std::string glb_bytes(const ViewerScene& scene) {
  auto ai = std::make_unique<aiScene>();
  ai->mRootNode = new aiNode("puzzle");
  // Puzzle frame (z up, mm) to glTF's (y up, m): a turn of -90° about x, then / 1000.
  const ai_real k = static_cast<ai_real>(0.001);
  ai->mRootNode->mTransformation = aiMatrix4x4(k, 0, 0, 0,   //
                                               0, 0, k, 0,   //
                                               0, -k, 0, 0,  //
                                               0, 0, 0, 1);
  std::vector<const ViewerPart*> meshed;
  for (const ViewerPart& p : scene.parts)
    if (!p.mesh.triangles.empty()) meshed.push_back(&p);
  ai->mNumMaterials = static_cast<unsigned>(meshed.size());
  ai->mMaterials = new aiMaterial*[std::max<std::size_t>(meshed.size(), 1)];
  ai->mNumMeshes = static_cast<unsigned>(meshed.size());
  ai->mMeshes = new aiMesh*[std::max<std::size_t>(meshed.size(), 1)];
  aiNode* core = nullptr;
  for (unsigned i = 0; i < meshed.size(); ++i) {
    const ViewerPart& p = *meshed[i];
    auto* mat = new aiMaterial();
    const aiString name(p.name);
    mat->AddProperty(&name, AI_MATKEY_NAME);
    const aiColor4D c = linear_colour(p.colour);
    mat->AddProperty(&c, 1, AI_MATKEY_BASE_COLOR);
    mat->AddProperty(&c, 1, AI_MATKEY_COLOR_DIFFUSE);
    const ai_real metallic = 0, roughness = static_cast<ai_real>(0.8);
    mat->AddProperty(&metallic, 1, AI_MATKEY_METALLIC_FACTOR);
    mat->AddProperty(&roughness, 1, AI_MATKEY_ROUGHNESS_FACTOR);
    ai->mMaterials[i] = mat;
    ai->mMeshes[i] = to_ai_mesh(p, i);
    aiNode* parent = ai->mRootNode;
    if (p.kind == "core_section") {
      if (!core) core = add_child(ai->mRootNode, new aiNode("core"));
      parent = core;
    }
    aiNode* node = add_child(parent, new aiNode(p.name));
    node->mNumMeshes = 1;
    node->mMeshes = new unsigned[1]{i};
  }
  Assimp::Exporter exporter;
  const aiExportDataBlob* blob = exporter.ExportToBlob(ai.get(), "glb2");
  if (!blob)
    throw Error(fmt::format("assimp's glTF 2 exporter failed: {}", exporter.GetErrorString()));
  Glb glb = split_glb(std::string(static_cast<const char*>(blob->data), blob->size));

  json doc = json::parse(glb.json_text);
  std::map<std::string, const ViewerPart*> by_name;
  for (const ViewerPart& p : scene.parts) by_name[p.name] = &p;
  for (json& node : doc["nodes"]) {
    const std::string name = node.value("name", "");
    if (auto it = by_name.find(name); it != by_name.end()) node["extras"] = extras_of(*it->second);
    if (name == "core") node["extras"] = {{"kind", "core"}};
    if (name == "puzzle")
      node["extras"] = {{"title", scene.title},
                        {"units",
                         "the meshes are in the puzzle frame: O at the origin, z up, "
                         "millimetres; this node turns them to glTF's y up, metres"},
                        {"base_fused", scene.base_fused},
                        {"polarity", scene.polarity}};
  }
  // assimp 5.2 lists extensions it never uses (KHR_materials_volume, FB_ngon_encoding):
  // keep only those the document names elsewhere.
  if (doc.contains("extensionsUsed")) {
    json used = doc["extensionsUsed"];
    doc.erase("extensionsUsed");
    const std::string rest = doc.dump();
    json kept = json::array();
    for (const auto& e : used)
      if (rest.find(fmt::format("\"{}\"", e.get<std::string>())) != std::string::npos)
        kept.push_back(e);
    if (!kept.empty()) doc["extensionsUsed"] = kept;
  }
  doc["asset"]["generator"] = fmt::format("sherd, with {}", doc["asset"].value("generator", ""));
  glb.json_text = doc.dump();
  return join_glb(glb);
}

}  // namespace sherd
