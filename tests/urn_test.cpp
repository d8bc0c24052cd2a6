#include "sherd/mesh/urn.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <numbers>

#include "sherd/base/errors.h"
#include "sherd/mesh/measure.h"
#include "sherd/mesh/topology.h"

namespace sherd {
namespace {

const std::filesystem::path kSaltdean =
    std::filesystem::path(SHERD_SOURCE_DIR) / "examples/saltdean-urn/profile.json";

class SaltdeanUrn : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { profile_ = new UrnProfile(read_urn_profile(kSaltdean)); }
  static void TearDownTestSuite() { delete profile_; }
  static UrnProfile* profile_;
};
UrnProfile* SaltdeanUrn::profile_ = nullptr;

void expect_watertight(const TriMesh& m) {
  TopologyReport r = analyze(m);
  EXPECT_TRUE(r.closed()) << r.summary();
  EXPECT_TRUE(r.consistently_oriented) << r.summary();
  EXPECT_EQ(r.components, 1u) << r.summary();
  EXPECT_GT(r.volume, 0) << r.summary();
}

TEST_F(SaltdeanUrn, ProfileLooksLikeTheUrn) {
  EXPECT_EQ(profile_->name, "saltdean-urn");
  EXPECT_DOUBLE_EQ(profile_->height(), 300);
  EXPECT_DOUBLE_EQ(profile_->wall_thickness, 10);
  EXPECT_FALSE(profile_->grooves.empty());
  EXPECT_FALSE(profile_->waves.empty());
}

TEST_F(SaltdeanUrn, ClosedOrientedAndOnePartAtEveryResolution) {
  for (std::size_t target : {1000u, 5000u, 40000u}) {
    SCOPED_TRACE(target);
    TriMesh m = make_urn(*profile_, target);
    expect_watertight(m);
    EXPECT_NEAR(double(m.triangles.size()), double(target), 0.1 * double(target));
    Box b = bounding_box(m);
    EXPECT_NEAR(b.min.z, 0, 1e-12);
    EXPECT_NEAR(b.max.z, 300, 1e-12);
  }
}

TEST_F(SaltdeanUrn, VolumeConvergesToIntegral) {
  double want = urn_volume(*profile_);
  // A 10 mm wall around a ~140 mm radius pot is a few litres of clay.
  EXPECT_GT(want, 1.5e6);
  EXPECT_LT(want, 5e6);
  TriMesh m = make_urn(*profile_, 200000);
  EXPECT_NEAR(signed_volume(m), want, 0.005 * want);
  EXPECT_NEAR(double(m.triangles.size()), 200000.0, 20000.0);
}

TEST_F(SaltdeanUrn, GroovesRemoveMaterial) {
  UrnProfile plain = *profile_;
  plain.grooves.clear();
  plain.waves.clear();
  double full = urn_volume(plain), decorated = urn_volume(*profile_);
  EXPECT_LT(decorated, full);
  EXPECT_GT(decorated, 0.99 * full);  // shallow: about a millimetre
}

TEST(Urn, CylinderVolumeIsAnalytic) {
  UrnProfile p;
  p.outer = {{50, 0}, {50, 100}};
  const double t = 10;
  double exact = std::numbers::pi * (50.0 * 50.0 * 100.0 - 40.0 * 40.0 * (100.0 - t));
  EXPECT_NEAR(urn_volume(p), exact, 1e-6 * exact);
  TriMesh m = make_urn(p, 100000);
  expect_watertight(m);
  EXPECT_NEAR(signed_volume(m), exact, 0.005 * exact);
  Box b = bounding_box(m);
  EXPECT_NEAR(b.max.x, 50, 1e-9);
}

TEST(Urn, SmallTargetsStayNearTarget) {
  UrnProfile p;
  p.outer = {{40, 0}, {60, 50}, {45, 100}};
  for (std::size_t target : {1000u, 1500u, 3000u, 12345u}) {
    TriMesh m = make_urn(p, target);
    expect_watertight(m);
    EXPECT_NEAR(double(m.triangles.size()), double(target), 0.1 * double(target)) << target;
  }
}

TEST(Urn, TooTightProfileIsGeometryError) {
  UrnProfile p;
  p.outer = {{30, 0}, {36, 40}, {30, 44}, {36, 48}, {30, 100}};  // a sharp bead
  EXPECT_THROW(make_urn(p, 2000), GeometryError);
  UrnProfile narrow;
  narrow.outer = {{8, 0}, {8, 100}};  // inner wall at the axis
  EXPECT_THROW(make_urn(narrow, 2000), GeometryError);
}

TEST(Urn, JsonErrorsNameTheField) {
  auto bad = [](const char* text) -> std::string {
    try {
      urn_profile_from_json(nlohmann::json::parse(text), "p.json");
    } catch (const ConfigError& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_NE(bad(R"({"profile": [[10, 0]]})").find("profile"), std::string::npos);
  EXPECT_NE(bad(R"({"profile": [[10, 5], [10, 100]]})").find("profile[0]"), std::string::npos);
  EXPECT_NE(bad(R"({"profile": [[10, 0], [10, 100], [10, 90]]})").find("profile[2]"),
            std::string::npos);
  EXPECT_NE(bad(R"({"profile": [[10, 0], [-1, 100]]})").find("radius"), std::string::npos);
  EXPECT_NE(bad(R"({"wall_thickness": 0, "profile": [[10, 0], [10, 100]]})").find("wall_thickness"),
            std::string::npos);
  EXPECT_NE(bad(R"({"profile": [[10, 0], [10, 100]], "grooves": [{"width": 2}]})").find("height"),
            std::string::npos);
  EXPECT_EQ(bad(R"({"profile": [[10, 0], [10, 100]]})"), "");
}

TEST(Urn, MissingProfileFileIsInputError) {
  EXPECT_THROW(read_urn_profile("/nonexistent/profile.json"), InputError);
}

}  // namespace
}  // namespace sherd

namespace sherd {
namespace {

TEST(Urn, OuterSurfaceIsOpenOnlyAtTheMouth) {
  UrnProfile p = read_urn_profile(std::filesystem::path(SHERD_SOURCE_DIR) /
                                  "examples/saltdean-urn/profile.json");
  TriMesh solid = make_urn(p, 20000);
  TriMesh outer = make_urn(p, 20000, UrnSurface::Outer);
  TopologyReport t = analyze(outer);
  EXPECT_EQ(t.non_manifold_edges, 0u);
  EXPECT_TRUE(t.consistently_oriented);
  EXPECT_EQ(t.components, 1u);
  ASSERT_GT(t.boundary_edges, 8u);
  // Every boundary edge lies on the rim, at the top: the only hole is the mouth.
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> uses;
  for (const auto& tri : outer.triangles)
    for (int k = 0; k < 3; ++k) ++uses[std::minmax(tri[k], tri[(k + 1) % 3])];
  for (const auto& [edge, n] : uses)
    if (n == 1) {
      EXPECT_NEAR(outer.vertices[edge.first].z, p.height(), 1e-9);
      EXPECT_NEAR(outer.vertices[edge.second].z, p.height(), 1e-9);
    }
  Box b = bounding_box(outer);
  EXPECT_NEAR(b.max.z, p.height(), 1e-9);
  EXPECT_NEAR(bounding_box(solid).max.z, b.max.z, 1e-9);
}

}  // namespace
}  // namespace sherd
