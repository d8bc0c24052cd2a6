// The core cut to what O sees (shell/star_core.h), by its invariants: closed and
// outward, every ray from O leaves it once, inside the core it was cut from,
// and the part hidden from O gone.
#include "sherd/shell/star_core.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "shell_fixtures.h"
#include "sherd/mesh/measure.h"
#include "sherd/mesh/raycast.h"
#include "sherd/mesh/topology.h"

namespace sherd {
namespace {

// A closed surface of revolution about z through the profile (r, z), which
// starts and ends on the axis.
TriMesh revolve(const std::vector<std::pair<double, double>>& rz, int segments) {
  TriMesh m;
  m.vertices.push_back({0, 0, rz.front().second});
  for (std::size_t i = 1; i + 1 < rz.size(); ++i)
    for (int j = 0; j < segments; ++j) {
      double th = 2 * std::numbers::pi * j / segments;
      m.vertices.push_back({rz[i].first * std::cos(th), rz[i].first * std::sin(th), rz[i].second});
    }
  m.vertices.push_back({0, 0, rz.back().second});
  const auto rings = static_cast<std::uint32_t>(rz.size() - 2);
  const auto top = static_cast<std::uint32_t>(m.vertices.size() - 1);
  auto v = [&](std::uint32_t i, int j) {
    return static_cast<std::uint32_t>(1 + i * segments + (j % segments));
  };
  for (int j = 0; j < segments; ++j) {
    m.triangles.push_back({0, v(0, j + 1), v(0, j)});
    m.triangles.push_back({top, v(rings - 1, j), v(rings - 1, j + 1)});
    for (std::uint32_t i = 0; i + 1 < rings; ++i) {
      m.triangles.push_back({v(i, j), v(i, j + 1), v(i + 1, j + 1)});
      m.triangles.push_back({v(i, j), v(i + 1, j + 1), v(i + 1, j)});
    }
  }
  if (signed_volume(m) < 0)
    for (auto& t : m.triangles) std::swap(t[1], t[2]);
  return m;
}

// A mushroom around O: a stem of radius 10 from z = -20 to 20, a cap of
// radius 40 from z = 20 to 40. Seen from O, the underside of the cap beyond
// r = 10 hides behind the stem's wall.
TriMesh mushroom() {
  return revolve({{0, -20}, {10, -20}, {10, 20}, {40, 20}, {40, 40}, {0, 40}}, 96);
}

}  // namespace

namespace testing {
// A stack of two cylinders around O (radius 40, |z| < 15, and radius 20 up to z = 45): the
// shoulder at z = 15 and the tall narrow top have faces far from square to the rays.
inline TriMesh revolve_for_slope() {
  return ::sherd::revolve({{0, -15}, {40, -15}, {40, 15}, {20, 15}, {20, 45}, {0, 45}}, 96);
}
}  // namespace testing

namespace {

TEST(StarCore, CutsWhatOCannotSee) {
  const TriMesh core = mushroom();
  auto star = star_shaped_core(core, 1.0);
  ASSERT_TRUE(star.has_value());
  TopologyReport t = analyze(star->core);
  EXPECT_TRUE(t.closed());
  EXPECT_TRUE(t.consistently_oriented);
  EXPECT_EQ(t.components, 1u);
  EXPECT_GT(star->volume, 0);
  // What the rays measure as hidden is what the cut removed (to the rays' spacing).
  EXPECT_NEAR(star->volume + star->hidden_volume, signed_volume(core), 0.02 * signed_volume(core));
  // The cap hangs over the stem: most of it is hidden.
  EXPECT_GT(star->hidden_volume, 0.5 * signed_volume(core));

  const Bvh original = build_bvh(core), cut = build_bvh(star->core);
  const Vec3 hidden{38, 0, 22}, seen{5, 0, 35}, stem{0, 8, -15};
  EXPECT_TRUE(is_inside(original, hidden));
  EXPECT_FALSE(is_inside(cut, hidden));
  EXPECT_TRUE(is_inside(cut, seen));
  EXPECT_TRUE(is_inside(cut, stem));
  // Star-shaped: every ray from O leaves it exactly once.
  for (const Vec3& d : testing::sphere_directions(400))
    EXPECT_EQ(ray_hits(cut, Vec3{0, 0, 0}, d).size(), 1u) << d.x << " " << d.y << " " << d.z;
  // Within the core it was cut from, to about the ray spacing.
  for (std::size_t k = 0; k < star->core.vertices.size(); k += 37) {
    const Vec3& p = star->core.vertices[k];
    EXPECT_TRUE(is_inside(original, p * 0.999) || distance_to_surface(original, p) < 1.5)
        << p.x << " " << p.y << " " << p.z;
  }
}

TEST(StarCore, KeepsACoreThatOSeesWhole) {
  const TriMesh ball = testing::uv_sphere(50, 48, 96);
  auto star = star_shaped_core(ball, 1.0);
  ASSERT_TRUE(star.has_value());
  EXPECT_EQ(star->hidden_volume, 0);
  EXPECT_NEAR(star->volume, signed_volume(ball), 0.01 * signed_volume(ball));
  // O outside the core: nothing to cut from.
  EXPECT_FALSE(star_shaped_core(testing::uv_sphere(10, 16, 32, Vec3{40, 0, 0}), 1.0).has_value());
}

}  // namespace
}  // namespace sherd

namespace sherd {
namespace {

TEST(StarCore, SlopeLimitLowersSteepFlanks) {
  const TriMesh core = testing::revolve_for_slope();
  auto flat = star_shaped_core(core, 1.0);
  auto limited = star_shaped_core(core, 1.0, 45);
  ASSERT_TRUE(flat && limited);
  EXPECT_EQ(flat->lowered_volume, 0);
  EXPECT_GT(limited->lowered_volume, 0);
  EXPECT_LT(limited->volume, flat->volume);
  // Every face leans at most about 45 degrees from the ray through it (98 % of the area within
  // 50: a cell of the ray grid tilts a little more than its edges).
  double steep = 0, total = 0;
  for (const auto& t : limited->core.triangles) {
    const Vec3 &a = limited->core.vertices[t[0]], &b = limited->core.vertices[t[1]],
               &c = limited->core.vertices[t[2]];
    const Vec3 n = cross(b - a, c - a);
    const double area = norm(n) / 2;
    if (area <= 0) continue;
    const double cosine = dot(normalized(n), normalized(a + b + c));
    total += area;
    if (cosine < std::cos(50 * std::numbers::pi / 180)) steep += area;
  }
  EXPECT_LT(steep, 0.02 * total);
  // A ball's surface is everywhere square to the rays: nothing to lower.
  auto ball = star_shaped_core(testing::uv_sphere(50, 48, 96), 1.0, 45);
  ASSERT_TRUE(ball.has_value());
  EXPECT_EQ(ball->lowered_volume, 0);
}

}  // namespace
}  // namespace sherd
