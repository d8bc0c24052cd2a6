// Everything that touches OpenVDB lives in this file, built as its own module
// (see vdb_module.h): its headers are heavy and its library slow to link.
#include "sherd/shell/vdb_module.h"

#include <openvdb/openvdb.h>
#include <openvdb/tools/MeshToVolume.h>
#include <openvdb/tools/ParticlesToLevelSet.h>
#include <openvdb/tools/SignedFloodFill.h>
#include <openvdb/tools/VolumeToMesh.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <exception>
#include <mutex>

namespace sherd {
namespace {

void init_openvdb() {
  static std::once_flag once;
  std::call_once(once, [] { openvdb::initialize(); });
}

struct VdbMesh {
  std::vector<openvdb::Vec3s> points;
  std::vector<openvdb::Vec3I> tris;
  std::vector<openvdb::Vec4I> quads;
};

VdbMesh vdb_mesh(const TriMesh& mesh) {
  VdbMesh m;
  m.points.reserve(mesh.vertices.size());
  for (const Vec3& v : mesh.vertices)
    m.points.emplace_back(static_cast<float>(v.x), static_cast<float>(v.y),
                          static_cast<float>(v.z));
  m.tris.reserve(mesh.triangles.size());
  for (const auto& t : mesh.triangles) m.tris.emplace_back(t[0], t[1], t[2]);
  return m;
}

openvdb::FloatGrid::Ptr signed_distance(const TriMesh& mesh, double voxel, float interior_voxels,
                                        float exterior_voxels) {
  init_openvdb();
  auto xform = openvdb::math::Transform::createLinearTransform(voxel);
  VdbMesh m = vdb_mesh(mesh);
  return openvdb::tools::meshToSignedDistanceField<openvdb::FloatGrid>(
      *xform, m.points, m.tris, m.quads, exterior_voxels, interior_voxels);
}

openvdb::FloatGrid::Ptr winding_distance(const TriMesh& mesh, double voxel, float band,
                                         const BandSign& inside) {
  init_openvdb();
  auto xform = openvdb::math::Transform::createLinearTransform(voxel);
  VdbMesh m = vdb_mesh(mesh);
  auto grid = openvdb::tools::meshToUnsignedDistanceField<openvdb::FloatGrid>(
      *xform, m.points, m.tris, m.quads, band);
  std::vector<openvdb::Coord> coords;
  for (auto it = grid->cbeginValueOn(); it; ++it) coords.push_back(it.getCoord());
  // Each band voxel's index, so the sign can follow neighbours within the band.
  auto index = openvdb::Int32Grid::create(-1);
  auto index_acc = index->getAccessor();
  for (std::size_t i = 0; i < coords.size(); ++i)
    index_acc.setValue(coords[i], static_cast<std::int32_t>(i));
  std::vector<BandPoint> points(coords.size());
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, coords.size(), 4096), [&](const auto& r) {
    auto acc = grid->getConstAccessor();  // one per task: accessors cache, so are not shared
    auto idx = index->getConstAccessor();
    for (std::size_t i = r.begin(); i != r.end(); ++i) {
      const openvdb::Vec3d w = grid->indexToWorld(coords[i]);
      BandPoint& p = points[i];
      p.p = Vec3{w.x(), w.y(), w.z()};
      p.distance = acc.getValue(coords[i]);
      for (int k = 0; k < 3; ++k) {
        openvdb::Coord c = coords[i];
        c[k] += 1;
        std::int32_t j = -1;
        if (idx.probeValue(c, j)) p.next[k] = j;
      }
    }
  });
  index.reset();
  std::vector<char> in;
  inside(points, &in);
  auto write = grid->getAccessor();
  for (std::size_t i = 0; i < coords.size(); ++i)
    if (in[i]) write.setValue(coords[i], -write.getValue(coords[i]));
  openvdb::tools::signedFloodFill(grid->tree());
  grid->setGridClass(openvdb::GRID_LEVEL_SET);
  return grid;
}

TriMesh mesh_level(const openvdb::FloatGrid& grid, double isovalue, double adaptivity) {
  std::vector<openvdb::Vec3s> points;
  std::vector<openvdb::Vec3I> tris;
  std::vector<openvdb::Vec4I> quads;
  openvdb::tools::volumeToMesh(grid, points, tris, quads, isovalue, adaptivity);
  TriMesh out;
  out.vertices.reserve(points.size());
  for (const auto& p : points) out.vertices.push_back({p.x(), p.y(), p.z()});
  out.triangles.reserve(tris.size() + 2 * quads.size());
  for (const auto& t : tris) out.triangles.push_back({t[0], t[1], t[2]});
  for (const auto& q : quads) {
    out.triangles.push_back({q[0], q[1], q[2]});
    out.triangles.push_back({q[0], q[2], q[3]});
  }
  return out;
}

// The particle list ParticlesToLevelSet reads.
struct Particles {
  using PosType = openvdb::Vec3R;
  const std::vector<Vec3>& points;
  std::size_t size() const { return points.size(); }
  void getPos(std::size_t n, openvdb::Vec3R& xyz) const {
    xyz = openvdb::Vec3R(points[n].x, points[n].y, points[n].z);
  }
};

double most_negative(const openvdb::FloatGrid& grid) {
  float lo = grid.background();
  for (auto it = grid.cbeginValueAll(); it; ++it) lo = std::min(lo, *it);
  return lo;
}

}  // namespace
}  // namespace sherd

namespace sherd {
namespace {

// Meshes the grid make() returns at each isovalue; errors go to *error, not out of the module.
template <typename MakeGrid>
bool mesh_levels(MakeGrid make, const double* isovalues, std::size_t levels, double adaptivity,
                 std::vector<TriMesh>* out, double* lowest, std::string* error) {
  try {
    auto grid = make();
    *lowest = most_negative(*grid);
    out->clear();
    for (std::size_t i = 0; i < levels; ++i)
      out->push_back(mesh_level(*grid, isovalues[i], adaptivity));
    return true;
  } catch (const std::exception& e) {
    *error = e.what();
  } catch (...) {
    *error = "unknown error in OpenVDB";
  }
  return false;
}

}  // namespace
}  // namespace sherd

extern "C" __attribute__((visibility("default"))) bool sherd_vdb_level_sets(
    const sherd::TriMesh* mesh, double voxel, float band, float exterior_band,
    const double* isovalues, std::size_t levels, double adaptivity,
    std::vector<sherd::TriMesh>* out, double* most_negative, std::string* error) {
  return sherd::mesh_levels(
      [&] { return sherd::signed_distance(*mesh, voxel, band, exterior_band); }, isovalues, levels,
      adaptivity, out, most_negative, error);
}

extern "C" __attribute__((visibility("default"))) bool sherd_vdb_winding_level_sets(
    const sherd::TriMesh* mesh, double voxel, float band, const sherd::BandSign* inside,
    const double* isovalues, std::size_t levels, double adaptivity,
    std::vector<sherd::TriMesh>* out, double* most_negative, std::string* error) {
  return sherd::mesh_levels([&] { return sherd::winding_distance(*mesh, voxel, band, *inside); },
                            isovalues, levels, adaptivity, out, most_negative, error);
}

extern "C" __attribute__((visibility("default"))) bool sherd_vdb_ball_union(
    const std::vector<sherd::Vec3>* points, double voxel, double radius, sherd::TriMesh* out,
    std::string* error) {
  try {
    sherd::init_openvdb();
    auto grid = openvdb::createLevelSet<openvdb::FloatGrid>(voxel, 3.0);
    openvdb::tools::particlesToSdf(sherd::Particles{*points}, *grid, radius);
    *out = sherd::mesh_level(*grid, 0.0, 0.0);
    return true;
  } catch (const std::exception& e) {
    *error = e.what();
  } catch (...) {
    *error = "unknown error in OpenVDB";
  }
  return false;
}
