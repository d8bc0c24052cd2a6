// Everything that touches OpenVDB lives in this file: its headers are heavy.
#include "sherd/shell/offset.h"

#include <openvdb/openvdb.h>
#include <openvdb/tools/MeshToVolume.h>
#include <openvdb/tools/VolumeToMesh.h>

#include <algorithm>
#include <mutex>

#include "sherd/mesh/measure.h"

namespace sherd {
namespace {

void init_openvdb() {
  static std::once_flag once;
  std::call_once(once, [] { openvdb::initialize(); });
}

openvdb::FloatGrid::Ptr signed_distance(const TriMesh& mesh, double voxel, float interior_voxels) {
  init_openvdb();
  auto xform = openvdb::math::Transform::createLinearTransform(voxel);
  std::vector<openvdb::Vec3s> points;
  points.reserve(mesh.vertices.size());
  for (const Vec3& v : mesh.vertices)
    points.emplace_back(static_cast<float>(v.x), static_cast<float>(v.y), static_cast<float>(v.z));
  std::vector<openvdb::Vec3I> tris;
  tris.reserve(mesh.triangles.size());
  for (const auto& t : mesh.triangles) tris.emplace_back(t[0], t[1], t[2]);
  std::vector<openvdb::Vec4I> quads;
  return openvdb::tools::meshToSignedDistanceField<openvdb::FloatGrid>(*xform, points, tris, quads,
                                                                      3.0f, interior_voxels);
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
  // OpenVDB's winding is the opposite of ours; decide by the volume, not by convention.
  if (signed_volume(out) < 0)
    for (auto& t : out.triangles) std::swap(t[1], t[2]);
  return out;
}

double most_negative(const openvdb::FloatGrid& grid) {
  float lo = grid.background();
  for (auto it = grid.cbeginValueAll(); it; ++it) lo = std::min(lo, *it);
  return lo;
}

}  // namespace

LevelSetOffsets level_set_offsets(const TriMesh& closed, double voxel,
                                  const std::vector<double>& depths, double adaptivity) {
  double deepest_wanted = 0;
  for (double d : depths) deepest_wanted = std::max(deepest_wanted, d);
  float band = static_cast<float>(deepest_wanted / voxel + 3.0);
  auto grid = signed_distance(closed, voxel, band);
  LevelSetOffsets out;
  double lo = most_negative(*grid);
  out.deepest = -lo;
  out.deepest_capped = lo <= -0.999 * band * voxel;
  for (double d : depths) out.surfaces.push_back(mesh_level(*grid, -d, adaptivity));
  return out;
}

double deepest_interior_distance(const TriMesh& closed, double voxel) {
  Box box = bounding_box(closed);
  Vec3 s = box.size();
  double half_extent = 0.5 * std::max({s.x, s.y, s.z});
  auto grid = signed_distance(closed, voxel, static_cast<float>(half_extent / voxel + 2.0));
  return -most_negative(*grid);
}

}  // namespace sherd
