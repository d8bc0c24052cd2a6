#include "sherd/mesh/frame.h"

#include <gtest/gtest.h>

#include "sherd/base/errors.h"
#include "sherd/mesh/measure.h"

namespace sherd {
namespace {

// A box 2 x 4 x 8 with a corner at (10, 20, 30), outward oriented.
TriMesh box() {
  TriMesh m;
  for (int i = 0; i < 8; ++i)
    m.vertices.push_back(
        {10 + 2.0 * (i & 1), 20 + 4.0 * ((i >> 1) & 1), 30 + 8.0 * ((i >> 2) & 1)});
  m.triangles = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                 {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  return m;
}

double det(const Mat3& r) {
  return r.m[0][0] * (r.m[1][1] * r.m[2][2] - r.m[1][2] * r.m[2][1]) -
         r.m[0][1] * (r.m[1][0] * r.m[2][2] - r.m[1][2] * r.m[2][0]) +
         r.m[0][2] * (r.m[1][0] * r.m[2][1] - r.m[1][1] * r.m[2][0]);
}

TEST(Frame, UpRotationsAreProperAndMapUpToZ) {
  const Vec3 axes[6] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {-1, 0, 0}, {0, -1, 0}, {0, 0, -1}};
  const Axis up[6] = {Axis::X, Axis::Y, Axis::Z, Axis::NegX, Axis::NegY, Axis::NegZ};
  for (int i = 0; i < 6; ++i) {
    Mat3 r = up_rotation(up[i]);
    EXPECT_NEAR(det(r), 1.0, 1e-15);
    Vec3 z = r * axes[i];
    EXPECT_NEAR(z.z, 1.0, 1e-15);
  }
}

TEST(Frame, ZUpScalesToHeightAndCentresBox) {
  FrameOptions opt;
  opt.height = 300;
  Framed f = put_in_frame(box(), opt);
  EXPECT_NEAR(f.scale, 300.0 / 8.0, 1e-12);
  Box b = bounding_box(f.mesh);
  EXPECT_NEAR(b.size().z, 300, 1e-9);
  EXPECT_NEAR(b.size().x, 75, 1e-9);
  EXPECT_NEAR(norm(b.centre()), 0, 1e-9);
  EXPECT_NEAR(signed_volume(f.mesh), 2 * 4 * 8 * std::pow(f.scale, 3), 1e-6);
}

TEST(Frame, YUpKeepsOrientationAndPutsYAlongZ) {
  FrameOptions opt;
  opt.up = Axis::Y;
  opt.height = 100;
  Framed f = put_in_frame(box(), opt);
  Box b = bounding_box(f.mesh);
  EXPECT_NEAR(b.size().z, 100, 1e-9);       // the y extent (4) became the height
  EXPECT_NEAR(b.size().y, 8 * 25.0, 1e-9);  // z extent 8, scaled by 100 / 4
  EXPECT_GT(signed_volume(f.mesh), 0);
}

TEST(Frame, XUpKeepsOrientation) {
  FrameOptions opt;
  opt.up = Axis::X;
  opt.height = 10;
  Framed f = put_in_frame(box(), opt);
  EXPECT_NEAR(bounding_box(f.mesh).size().z, 10, 1e-9);
  EXPECT_NEAR(signed_volume(f.mesh), 2 * 4 * 8 * 125.0, 1e-6);
}

TEST(Frame, GivenCentreGoesToOrigin) {
  FrameOptions opt;
  opt.height = 8;  // scale 1
  opt.centre = Vec3{11, 22, 30};
  Framed f = put_in_frame(box(), opt);
  Box b = bounding_box(f.mesh);
  EXPECT_NEAR(b.min.x, -1, 1e-12);
  EXPECT_NEAR(b.min.y, -2, 1e-12);
  EXPECT_NEAR(b.min.z, 0, 1e-12);
  EXPECT_EQ(f.centre, (Vec3{11, 22, 30}));
}

TEST(Frame, NonPositiveHeightIsConfigError) {
  FrameOptions opt;
  opt.height = -1;
  try {
    put_in_frame(box(), opt);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(), "mesh.height = -1 must be > 0 (millimetres)");
  }
  opt.height = 0;
  EXPECT_THROW(put_in_frame(box(), opt), ConfigError);
}

TEST(Frame, FlatMeshIsGeometryError) {
  TriMesh m;
  m.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  m.triangles = {{0, 1, 2}};
  EXPECT_THROW(put_in_frame(m, {}), GeometryError);
}

TEST(Frame, ParseAxis) {
  EXPECT_EQ(parse_axis("x"), Axis::X);
  EXPECT_EQ(parse_axis("+Y"), Axis::Y);
  EXPECT_EQ(parse_axis("Z"), Axis::Z);
  EXPECT_THROW(parse_axis("w"), ConfigError);
  EXPECT_THROW(parse_axis(""), ConfigError);
  EXPECT_EQ(parse_axis("-z"), Axis::NegZ);
  EXPECT_EQ(parse_axis("-X"), Axis::NegX);
  EXPECT_THROW(parse_axis("-"), ConfigError);
  EXPECT_THROW(parse_axis("--y"), ConfigError);
  try {
    parse_axis("up");
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("mesh.up"), std::string::npos);
  }
}

}  // namespace
}  // namespace sherd
