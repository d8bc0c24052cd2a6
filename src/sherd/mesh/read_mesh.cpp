#include "sherd/mesh/read_mesh.h"

#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <fmt/format.h>
#include <unistd.h>

#include <assimp/Importer.hpp>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <memory>
#include <system_error>

#include "sherd/base/cancel.h"
#include "sherd/base/errors.h"

namespace sherd {
namespace {

std::string formats_hint() { return "export it as STL, OBJ, PLY, OFF or glb"; }

// A binary STL is exactly 84 + 50 n bytes; ascii STL practically never is.
// Read by hand and welded on the fly: the common scan format, and no
// triangle soup is ever built.
bool read_binary_stl(const std::filesystem::path& path, TriMesh& out, WeldStats* stats) {
  std::error_code ec;
  auto size = std::filesystem::file_size(path, ec);
  if (ec || size < 84) return false;
  std::ifstream in(path, std::ios::binary);
  char header[84];
  if (!in || !in.read(header, 84)) return false;
  std::uint32_t n = 0;
  std::memcpy(&n, header + 80, 4);
  if (size != 84 + 50ull * n) return false;
  std::unique_ptr<char[]> buf(new char[size - 84]);  // uninitialised: no page is touched twice
  if (!in.read(buf.get(), static_cast<std::streamsize>(size - 84))) return false;
  Welder welder(3ull * n);
  out.triangles.reserve(n);
  std::size_t dropped = 0;
  for (std::uint32_t t = 0; t < n; ++t) {
    float f[9];
    std::memcpy(f, buf.get() + 50ull * t + 12, sizeof f);  // skip the facet normal
    std::array<std::uint32_t, 3> tri{};
    for (int k = 0; k < 3; ++k) {
      Vec3 p{f[3 * k], f[3 * k + 1], f[3 * k + 2]};
      if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
        throw InputError(fmt::format(
            "{}: has vertices with NaN or infinite coordinates; repair it in a mesh editor",
            path.string()));
      tri[k] = welder.add(p);
    }
    if (tri[0] == tri[1] || tri[1] == tri[2] || tri[0] == tri[2])
      ++dropped;
    else
      out.triangles.push_back(tri);
  }
  out.vertices = std::move(welder.vertices());
  // Positions only degenerate triangles used go away, as weld() does.
  if (dropped > 0) out = weld(out);
  if (stats) *stats = {3ull * n, out.vertices.size(), dropped};
  return true;
}

aiMatrix4x4 world_transform(const aiNode* node) {
  aiMatrix4x4 m;
  for (; node; node = node->mParent) m = node->mTransformation * m;
  return m;
}

void append_node(const aiScene* scene, const aiNode* node, TriMesh& out) {
  aiMatrix4x4 xf = world_transform(node);
  for (unsigned i = 0; i < node->mNumMeshes; ++i) {
    const aiMesh* mesh = scene->mMeshes[node->mMeshes[i]];
    auto base = static_cast<std::uint32_t>(out.vertices.size());
    for (unsigned v = 0; v < mesh->mNumVertices; ++v) {
      aiVector3D p = xf * mesh->mVertices[v];
      out.vertices.push_back({p.x, p.y, p.z});
    }
    for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
      const aiFace& face = mesh->mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines
      out.triangles.push_back(
          {base + face.mIndices[0], base + face.mIndices[1], base + face.mIndices[2]});
    }
  }
  for (unsigned c = 0; c < node->mNumChildren; ++c) append_node(scene, node->mChildren[c], out);
}

InputError point_cloud_error(const std::filesystem::path& path) {
  return InputError(
      fmt::format("{}: holds points but no faces (a point cloud, not a surface); reconstruct a "
                  "surface first (MeshLab: Filters > Remeshing > Screened Poisson) and export "
                  "that mesh",
                  path.string()));
}

TriMesh read_with_assimp(const std::filesystem::path& path) {
  Assimp::Importer importer;
  // No aiProcess_JoinIdenticalVertices: slow and it compares normals too,
  // which leaves a scan open. weld() joins by position afterwards.
  const aiScene* scene = importer.ReadFile(path.string(), aiProcess_Triangulate);
  if (!scene || !scene->mRootNode) {
    // assimp's text may hold line breaks and ends with a full stop; keep one line.
    std::string why = importer.GetErrorString();
    for (char& c : why)
      if (c == '\n' || c == '\r') c = ' ';
    while (!why.empty() && (why.back() == '.' || why.back() == ' ')) why.pop_back();
    if (why.find("no valid faces") != std::string::npos)  // assimp's words for a point cloud
      throw point_cloud_error(path);
    throw InputError(
        fmt::format("{}: cannot read the mesh ({}); {}", path.string(), why, formats_hint()));
  }
  TriMesh out;
  append_node(scene, scene->mRootNode, out);
  // A file of points alone (some PLY point clouds load as a mesh of points, whose
  // coordinates assimp may not even read right): say what it is, not what its points hold.
  if (out.triangles.empty() && !out.vertices.empty()) throw point_cloud_error(path);
  return out;
}

}  // namespace

TriMesh read_mesh(const std::filesystem::path& path, WeldStats* stats) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec))
    throw InputError(fmt::format("{}: no such file", path.string()));
  if (std::filesystem::is_directory(path, ec))
    throw InputError(
        fmt::format("{}: is a folder, not a mesh file; give the path of the scan", path.string()));
  if (std::filesystem::file_size(path, ec) == 0)
    throw InputError(fmt::format("{}: the file is empty; {}", path.string(), formats_hint()));
  TriMesh mesh;
  if (!read_binary_stl(path, mesh, stats)) {
    TriMesh raw = read_with_assimp(path);
    for (const auto& t : raw.triangles)  // unused vertices do not matter
      for (std::uint32_t i : t) {
        const Vec3& v = raw.vertices[i];
        if (!std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z))
          throw InputError(fmt::format(
              "{}: has triangles with NaN or infinite coordinates; repair it in a mesh editor",
              path.string()));
      }
    mesh = weld(raw, stats);
  }
  if (mesh.triangles.empty())
    throw InputError(
        fmt::format("{}: contains no triangles; {} with faces, not only points or lines",
                    path.string(), formats_hint()));
  return mesh;
}

void write_stl(const TriMesh& mesh, const std::filesystem::path& path) {
  auto dir = path.parent_path().empty() ? std::filesystem::path(".") : path.parent_path();
  auto tmp =
      dir / fmt::format(".{}.tmp{}", path.filename().string(), static_cast<unsigned>(::getpid()));
  {
    std::ofstream out;
    {
      std::lock_guard created(cancel::file_mutex());  // none after a stopped run's cleanup
      out.open(tmp, std::ios::binary | std::ios::trunc);
    }
    if (!out)
      throw OutputError(
          fmt::format("{}: cannot write (folder missing or not writable); check the output folder",
                      path.string()));
    std::vector<char> buf(84 + 50 * mesh.triangles.size(), 0);
    const char header[] = "binary STL written by sherd";
    std::memcpy(buf.data(), header, sizeof header - 1);
    auto n = static_cast<std::uint32_t>(mesh.triangles.size());
    std::memcpy(buf.data() + 80, &n, 4);
    char* p = buf.data() + 84;
    for (const auto& t : mesh.triangles) {
      const Vec3 &a = mesh.vertices[t[0]], &b = mesh.vertices[t[1]], &c = mesh.vertices[t[2]];
      Vec3 nrm = normalized(cross(b - a, c - a));
      float f[12] = {float(nrm.x), float(nrm.y), float(nrm.z), float(a.x), float(a.y), float(a.z),
                     float(b.x),   float(b.y),   float(b.z),   float(c.x), float(c.y), float(c.z)};
      std::memcpy(p, f, sizeof f);
      p += 50;  // two attribute bytes stay zero
    }
    out.write(buf.data(), static_cast<std::streamsize>(buf.size()));
    out.close();
    if (!out) {
      std::error_code ignored;
      std::filesystem::remove(tmp, ignored);
      throw OutputError(
          fmt::format("{}: write failed (disk full?); free space and run again", path.string()));
    }
  }
  std::error_code ec;
  {
    std::lock_guard renamed(cancel::file_mutex());
    std::filesystem::rename(tmp, path, ec);
  }
  if (ec) {
    std::filesystem::remove(tmp, ec);
    throw OutputError(fmt::format("{}: cannot replace the file ({}); check permissions",
                                  path.string(), ec.message()));
  }
}

}  // namespace sherd
