#include <assimp/scene.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <assimp/Exporter.hpp>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "sherd/base/errors.h"
#include "sherd/mesh/measure.h"
#include "sherd/mesh/read_mesh.h"
#include "sherd/mesh/read_points.h"
#include "sherd/mesh/topology.h"
#include "sherd/mesh/weld.h"
#include "temp_dir.h"

namespace sherd {
namespace {

namespace fs = std::filesystem;
const fs::path kData = SHERD_TEST_DATA;

fs::path temp_dir() { return test::fresh_dir("mesh-io"); }

void expect_unit_cube(const TriMesh& m) {
  TopologyReport r = analyze(m);
  EXPECT_EQ(r.vertices, 8u);
  EXPECT_EQ(r.triangles, 12u);
  EXPECT_TRUE(r.closed());
  EXPECT_TRUE(r.consistently_oriented);
  EXPECT_NEAR(r.volume, 1.0, 1e-6);
}

std::string message_of(const fs::path& p) {
  try {
    read_mesh(p);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(MeshIo, ReadsCubeInEveryTextFormat) {
  for (const char* name : {"cube_ascii.stl", "cube.obj", "cube.ply", "cube.off"}) {
    SCOPED_TRACE(name);
    expect_unit_cube(read_mesh(kData / name));
  }
}

TEST(MeshIo, BinaryStlRoundTripWelds) {
  fs::path dir = temp_dir();
  TriMesh cube = read_mesh(kData / "cube.ply");
  write_stl(cube, dir / "cube.stl");
  EXPECT_EQ(fs::file_size(dir / "cube.stl"), 84u + 50u * 12u);
  WeldStats stats;
  TriMesh back = read_mesh(dir / "cube.stl", &stats);
  expect_unit_cube(back);
  EXPECT_EQ(stats.vertices_in, 36u);
  EXPECT_EQ(stats.vertices_out, 8u);
  // Nothing but the result is left in the folder (the temporary was renamed).
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1);
}

// Writes the cube as glb with assimp's exporter, under a node that moves it
// by (10, 0, 0), so the reader must apply node transforms.
bool export_glb(const TriMesh& cube, const fs::path& path) {
  aiScene scene;
  scene.mRootNode = new aiNode();
  scene.mRootNode->mTransformation = aiMatrix4x4(1, 0, 0, 10, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1);
  scene.mMaterials = new aiMaterial* [1] { new aiMaterial() };
  scene.mNumMaterials = 1;
  auto* mesh = new aiMesh();
  scene.mMeshes = new aiMesh* [1] { mesh };
  scene.mNumMeshes = 1;
  scene.mRootNode->mMeshes = new unsigned[1]{0};
  scene.mRootNode->mNumMeshes = 1;
  mesh->mNumVertices = static_cast<unsigned>(cube.vertices.size());
  mesh->mVertices = new aiVector3D[cube.vertices.size()];
  for (std::size_t i = 0; i < cube.vertices.size(); ++i)
    mesh->mVertices[i] =
        aiVector3D(float(cube.vertices[i].x), float(cube.vertices[i].y), float(cube.vertices[i].z));
  mesh->mNumFaces = static_cast<unsigned>(cube.triangles.size());
  mesh->mFaces = new aiFace[cube.triangles.size()];
  mesh->mPrimitiveTypes = aiPrimitiveType_TRIANGLE;
  for (std::size_t f = 0; f < cube.triangles.size(); ++f) {
    mesh->mFaces[f].mNumIndices = 3;
    mesh->mFaces[f].mIndices =
        new unsigned[3]{cube.triangles[f][0], cube.triangles[f][1], cube.triangles[f][2]};
  }
  Assimp::Exporter exporter;
  return exporter.Export(&scene, "glb2", path.string()) == AI_SUCCESS;
}

TEST(MeshIo, ReadsGlbWithNodeTransform) {
  fs::path dir = temp_dir();
  ASSERT_TRUE(export_glb(read_mesh(kData / "cube.off"), dir / "cube.glb"));
  TriMesh m = read_mesh(dir / "cube.glb");
  expect_unit_cube(m);
  EXPECT_NEAR(bounding_box(m).min.x, 10, 1e-6);
}

TEST(MeshIo, MissingFileNamesThePath) {
  std::string msg = message_of(kData / "no_such_scan.stl");
  EXPECT_NE(msg.find("no_such_scan.stl"), std::string::npos);
  EXPECT_NE(msg.find("no such file"), std::string::npos);
}

TEST(MeshIo, EmptyFileIsInputError) {
  std::string msg = message_of(kData / "empty.stl");
  EXPECT_NE(msg.find("empty.stl"), std::string::npos);
  EXPECT_NE(msg.find("empty"), std::string::npos);
}

TEST(MeshIo, CorruptAndUnknownFilesAreInputErrors) {
  for (const char* name : {"corrupt.stl", "not_a_mesh.xyz123"}) {
    std::string msg = message_of(kData / name);
    EXPECT_NE(msg.find(name), std::string::npos) << msg;
    EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
  }
}

// A binary PLY of points alone (with normals, as CGAL writes them), one point NaN: the
// message names a point cloud, never the NaN.
TEST(MeshIo, BinaryPlyPointCloudIsNamedAPointCloud) {
  const fs::path path = temp_dir() / "points.ply";
  {
    std::ofstream out(path, std::ios::binary);
    out << "ply\nformat binary_little_endian 1.0\nelement vertex 40\n";
    for (const char* p : {"x", "y", "z", "nx", "ny", "nz"}) out << "property double " << p << "\n";
    out << "end_header\n";
    for (int i = 0; i < 40; ++i) {
      const double v[6] = {i == 7 ? std::nan("") : std::cos(i), std::sin(i), 0.1 * i, 0, 0, 1};
      out.write(reinterpret_cast<const char*>(v), sizeof v);
    }
  }
  const std::string msg = message_of(path);
  EXPECT_NE(msg.find("points.ply: holds points but no faces"), std::string::npos) << msg;
  EXPECT_EQ(msg.find("NaN"), std::string::npos) << msg;
}

// The same file read as points: every finite point, at its coordinates, the normals ignored.
TEST(ReadPoints, BinaryPlyOfDoublesWithNormals) {
  const fs::path path = temp_dir() / "points.ply";
  for (const char* format : {"binary_little_endian", "binary_big_endian"}) {
    {
      std::ofstream out(path, std::ios::binary);
      out << "ply\nformat " << format << " 1.0\ncomment made by a test\nelement vertex 40\n";
      for (const char* p : {"nx", "x", "y", "z", "ny", "nz"})
        out << "property double " << p << "\n";
      out << "property uchar red\nend_header\n";
      const bool swap = std::string(format) == "binary_big_endian";
      for (int i = 0; i < 40; ++i) {
        const double v[6] = {0, i == 7 ? std::nan("") : std::cos(i), std::sin(i), 0.1 * i, 0, 1};
        for (double d : v) {
          char b[8];
          std::memcpy(b, &d, 8);
          if (swap) std::reverse(b, b + 8);
          out.write(b, 8);
        }
        out.put(static_cast<char>(200));
      }
    }
    const std::vector<Vec3> points = read_points(path);
    ASSERT_EQ(points.size(), 39u) << format;
    EXPECT_DOUBLE_EQ(points[7].x, std::cos(8));  // point 7 had a NaN
    EXPECT_DOUBLE_EQ(points[7].y, std::sin(8));
    EXPECT_DOUBLE_EQ(points[7].z, 0.8);
  }
}

TEST(ReadPoints, AsciiFormatsOfPointsAlone) {
  const fs::path dir = temp_dir();
  std::ofstream(dir / "a.off") << "OFF\n# points\n3 0 0\n1 2 3\n4 5 6\n7 8 9\n";
  std::ofstream(dir / "a.ply") << "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n"
                                  "property float y\nproperty float z\nend_header\n1 2 3\n4 5 "
                                  "6\n7 8 9\n";
  std::ofstream(dir / "a.obj") << "# scan\nv 1 2 3\nvn 0 0 1\nv 4 5 6\nv 7 8 9\n";
  std::ofstream(dir / "a.xyz") << "1 2 3 0 0 1\n4 5 6 0 0 1\n7 8 9 0 0 1\n";
  for (const char* name : {"a.off", "a.ply", "a.obj", "a.xyz"}) {
    const std::vector<Vec3> points = read_points(dir / name);
    ASSERT_EQ(points.size(), 3u) << name;
    EXPECT_EQ(points[1], (Vec3{4, 5, 6})) << name;
  }
}

TEST(ReadPoints, MeshesAreNotPointClouds) {
  EXPECT_TRUE(read_points(kData / "cube.off").empty());
  const fs::path dir = temp_dir();
  std::ofstream(dir / "m.obj") << "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
  std::ofstream(dir / "m.ply") << "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n"
                                  "property float y\nproperty float z\nelement face 1\nproperty "
                                  "list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 "
                                  "0\n3 0 1 2\n";
  EXPECT_TRUE(read_points(dir / "m.obj").empty());
  EXPECT_TRUE(read_points(dir / "m.ply").empty());
}

TEST(ReadPoints, ATruncatedBinaryPlyNamesTheFile) {
  const fs::path path = temp_dir() / "short.ply";
  std::ofstream(path, std::ios::binary) << "ply\nformat binary_little_endian 1.0\nelement vertex "
                                           "10\nproperty float x\nproperty float y\nproperty "
                                           "float z\nend_header\n0123456789";
  try {
    read_points(path);
    FAIL() << "no error";
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("short.ply: cannot read the points"), std::string::npos) << msg;
    EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
  }
}

// A NaN vertex no triangle uses is harmless; one a triangle uses is named.
TEST(MeshIo, OnlyNaNVerticesThatTrianglesUseAreErrors) {
  const fs::path unused = temp_dir() / "unused_nan.obj", used = temp_dir() / "used_nan.obj";
  std::ofstream(unused) << "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nv nan 0 0\n"
                           "f 1 3 2\nf 1 2 4\nf 2 3 4\nf 1 4 3\n";
  std::ofstream(used) << "v 0 0 0\nv 1 0 0\nv 0 1 0\nv nan 0 1\n"
                         "f 1 3 2\nf 1 2 4\nf 2 3 4\nf 1 4 3\n";
  EXPECT_EQ(read_mesh(unused).triangles.size(), 4u);
  const std::string msg = message_of(used);
  EXPECT_NE(msg.find("used_nan.obj: has triangles with NaN"), std::string::npos) << msg;
}

TEST(MeshIo, WriteToMissingFolderIsOutputError) {
  TriMesh cube = read_mesh(kData / "cube.off");
  EXPECT_THROW(write_stl(cube, "/nonexistent_sherd_dir/x.stl"), OutputError);
}

TEST(Weld, MergesExactDuplicatesAndDropsDegenerates) {
  TriMesh m;
  m.vertices = {{0, 0, 0},    {1, 0, 0}, {0, 1, 0}, {1, 0, 0},
                {-0.0, 1, 0}, {1, 1, 0}, {5, 5, 5}, {1, 0, 1e-12}};
  m.triangles = {{0, 1, 2}, {3, 5, 4}, {1, 3, 6}, {0, 7, 2}};
  WeldStats s;
  TriMesh w = weld(m, &s);
  EXPECT_EQ(w.triangles.size(), 3u);  // {1, 3, 6} collapses: 1 and 3 are one position
  EXPECT_EQ(s.degenerate_dropped, 1u);
  // 0,1(=3),2(=4),5,7 remain; 6 was used only by the dropped triangle.
  EXPECT_EQ(w.vertices.size(), 5u);
  EXPECT_EQ(s.vertices_out, 5u);
  for (const auto& t : w.triangles)
    for (auto i : t) EXPECT_LT(i, w.vertices.size());
}

TEST(Weld, KeepsNearButDistinctPositions) {
  TriMesh m;
  m.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1e-12, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  m.triangles = {{0, 1, 2}, {3, 4, 5}};
  EXPECT_EQ(weld(m).vertices.size(), 4u);
}

}  // namespace
}  // namespace sherd
