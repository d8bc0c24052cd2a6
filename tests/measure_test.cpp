#include "sherd/mesh/measure.h"

#include <gtest/gtest.h>

#include <cmath>

namespace sherd {
namespace {

TriMesh unit_cube_far_away() {
  TriMesh m;
  Vec3 o{1000, -2000, 500};
  for (int i = 0; i < 8; ++i)
    m.vertices.push_back(o + Vec3{double(i & 1), double((i >> 1) & 1), double((i >> 2) & 1)});
  m.triangles = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                 {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  return m;
}

TEST(Measure, CubeVolumeAreaAndBox) {
  TriMesh m = unit_cube_far_away();
  EXPECT_NEAR(signed_volume(m), 1.0, 1e-9);
  EXPECT_NEAR(surface_area(m), 6.0, 1e-9);
  Box b = bounding_box(m);
  EXPECT_NEAR(b.size().x, 1.0, 1e-12);
  EXPECT_NEAR(b.centre().y, -1999.5, 1e-12);
}

TEST(Measure, FlippedCubeHasNegativeVolume) {
  TriMesh m = unit_cube_far_away();
  for (auto& t : m.triangles) std::swap(t[1], t[2]);
  EXPECT_NEAR(signed_volume(m), -1.0, 1e-9);
}

}  // namespace
}  // namespace sherd

namespace sherd {
namespace {

TEST(Measure, TetrahedronAreaAndEmptyBox) {
  TriMesh m;
  m.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  m.triangles = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  EXPECT_NEAR(surface_area(m), 1.5 + std::sqrt(3.0) / 2, 1e-12);
  EXPECT_NEAR(signed_volume(m), 1.0 / 6.0, 1e-12);
  EXPECT_TRUE(bounding_box(TriMesh{}).empty());
  EXPECT_FALSE(bounding_box(m).empty());
}

}  // namespace
}  // namespace sherd
