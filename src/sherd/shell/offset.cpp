// Level sets through the OpenVDB module, loaded on first use (vdb_module.h).
#include "sherd/shell/offset.h"

#include <dlfcn.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <mutex>
#include <string>

#include "sherd/base/errors.h"
#include "sherd/mesh/measure.h"
#include "sherd/mesh/winding_band.h"
#include "sherd/shell/vdb_module.h"

namespace sherd {
namespace {

// SHERD_VDB_MODULE if set, else the module CMake built (its path is compiled
// in), else libsherd_vdb.so beside the sherd executable.
void* vdb_module() {
  static std::once_flag once;
  static void* handle = nullptr;
  static std::string failure;
  std::call_once(once, [] {
    std::vector<std::string> tried;
    std::vector<std::string> paths;
    if (const char* env = std::getenv("SHERD_VDB_MODULE"); env && *env) {
      paths.push_back(env);  // the one the user asked for, and no other
    } else {
      paths.push_back(SHERD_VDB_MODULE_PATH);
      std::error_code ec;
      const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
      if (!ec) paths.push_back((exe.parent_path() / "libsherd_vdb.so").string());
    }
    for (const std::string& p : paths) {
      void* h = dlopen(p.c_str(), RTLD_NOW | RTLD_LOCAL);
      if (!h) {
        tried.push_back(dlerror());
        continue;
      }
      if (dlsym(h, kVdbLevelSetsSymbol)) {
        handle = h;
        return;
      }
      tried.push_back(p + ": no " + kVdbLevelSetsSymbol);
    }
    failure = "cannot load sherd's OpenVDB module (" +
              (tried.empty() ? std::string("no path") : tried.front()) +
              "); rebuild with `make` or point SHERD_VDB_MODULE at libsherd_vdb.so";
  });
  if (!handle) throw GeometryError(failure);
  return handle;
}

template <typename Fn>
Fn vdb_function(const char* symbol) {
  void* handle = vdb_module();
  auto fn = reinterpret_cast<Fn>(dlsym(handle, symbol));
  if (!fn)
    throw GeometryError(std::string("sherd's OpenVDB module has no ") + symbol +
                        ": rebuild with `make`");
  return fn;
}

VdbLevelSets load_level_sets() {
  static VdbLevelSets fn = vdb_function<VdbLevelSets>(kVdbLevelSetsSymbol);
  return fn;
}

// OpenVDB's winding is the opposite of ours; decide by the volume, not by convention.
void orient_outward(std::vector<TriMesh>& meshes) {
  for (TriMesh& m : meshes)
    if (signed_volume(m) < 0)
      for (auto& t : m.triangles) std::swap(t[1], t[2]);
}

// Signed distance meshed at each isovalue, outward oriented.
std::vector<TriMesh> level_sets(const TriMesh& mesh, double voxel, float band, float exterior_band,
                                const std::vector<double>& isovalues, double adaptivity,
                                double& most_negative) {
  std::vector<TriMesh> out;
  std::string error;
  if (!load_level_sets()(&mesh, voxel, band, exterior_band, isovalues.data(), isovalues.size(),
                         adaptivity, &out, &most_negative, &error))
    throw GeometryError("OpenVDB: " + error);
  orient_outward(out);
  return out;
}

// The band on one side (side 1: inside, depths > 0; -1: outside) in voxels.
float band_to(const std::vector<double>& depths, double side, double voxel) {
  double farthest = -1;
  for (double d : depths) farthest = std::max(farthest, side * d);
  return static_cast<float>(farthest < 0 ? 1.0 : farthest / voxel + 2.5);
}

}  // namespace

LevelSetOffsets level_set_offsets(const TriMesh& closed, double voxel,
                                  const std::vector<double>& depths, double adaptivity) {
  // Each side's band reaches 2.5 voxels past the farthest level wanted on it:
  // every voxel a level's meshing reads, and the neighbours OpenVDB's
  // renormalisation reads for them, get the exact distance. A side with no
  // level needs only the voxels next to the surface (1 voxel: cheaper by a
  // fifth for a deep offset, and the same surfaces).
  const float interior = band_to(depths, 1.0, voxel), exterior = band_to(depths, -1.0, voxel);
  std::vector<double> isovalues;
  for (double d : depths) isovalues.push_back(-d);
  LevelSetOffsets out;
  double lo = 0;
  out.surfaces = level_sets(closed, voxel, interior, exterior, isovalues, adaptivity, lo);
  out.deepest = -lo;
  out.deepest_capped = lo <= -0.999 * interior * voxel;
  return out;
}

LevelSetOffsets winding_level_set_offsets(const TriMesh& soup, double voxel,
                                          const std::vector<double>& depths, double adaptivity) {
  double deepest_wanted = 0;
  for (double d : depths) deepest_wanted = std::max(deepest_wanted, d);
  const float band = static_cast<float>(deepest_wanted / voxel + 3.0);
  const BandSign inside = [&soup, voxel](const std::vector<BandPoint>& points,
                                         std::vector<char>* in) {
    *in = winding_band_inside(soup, points, voxel).inside;
  };
  std::vector<double> isovalues;
  for (double d : depths) isovalues.push_back(-d);
  LevelSetOffsets out;
  double lo = 0;
  std::string error;
  if (!vdb_function<VdbWindingLevelSets>(kVdbWindingLevelSetsSymbol)(
          &soup, voxel, band, &inside, isovalues.data(), isovalues.size(), adaptivity,
          &out.surfaces, &lo, &error))
    throw GeometryError("OpenVDB: " + error);
  orient_outward(out.surfaces);
  out.deepest = -lo;
  out.deepest_capped = lo <= -0.999 * band * voxel;
  return out;
}

TriMesh ball_union_surface(const std::vector<Vec3>& points, double voxel, double radius) {
  std::vector<TriMesh> out(1);
  std::string error;
  if (!vdb_function<VdbBallUnion>(kVdbBallUnionSymbol)(&points, voxel, radius, &out[0], &error))
    throw GeometryError("OpenVDB: " + error);
  orient_outward(out);
  return std::move(out[0]);
}

double deepest_interior_distance(const TriMesh& closed, double voxel) {
  Box box = bounding_box(closed);
  Vec3 s = box.size();
  double half_extent = 0.5 * std::max({s.x, s.y, s.z});
  double lo = 0;
  level_sets(closed, voxel, static_cast<float>(half_extent / voxel + 2.0), 3.0f, {}, 0, lo);
  return -lo;
}

}  // namespace sherd
