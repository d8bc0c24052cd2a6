#include "sherd/mesh/winding.h"

#include <gtest/gtest.h>

#include <cmath>

#include "shell_fixtures.h"
#include "sherd/base/rng.h"

namespace sherd {
namespace {

using testing::uv_sphere;

// Points inside, outside and near the surface of a ball of radius 50.
std::vector<Vec3> probes() {
  Rng rng(7);
  std::vector<Vec3> out;
  for (int i = 0; i < 300; ++i) {
    Vec3 d = rng.unit_vector();
    out.push_back(d * (100 * rng.uniform()));  // 0 .. 100 mm from the centre
  }
  return out;
}

TEST(WindingNumber, TreeAgreesWithBruteForce) {
  TriMesh ball = uv_sphere(50, 32, 64);
  WindingNumber w(ball);
  for (const Vec3& q : probes()) {
    double exact = WindingNumber::brute_force(ball, q);
    // First-order clusters: within a few hundredths, far from the 1/2 that decides inside.
    EXPECT_NEAR(w(q), exact, 0.05) << q.x << " " << q.y << " " << q.z;
    if (norm(q) < 48) {
      EXPECT_NEAR(exact, 1, 1e-9);
    }
    if (norm(q) > 52) {
      EXPECT_NEAR(exact, 0, 1e-9);
    }
  }
}

// A soup with what real scans have: holes, a duplicated part with its
// triangles flipped and then flipped back, stray triangles; still about 1
// inside and 0 outside away from the holes.
TEST(WindingNumber, HolesAndDuplicatesStillTellInsideFromOutside) {
  TriMesh ball = uv_sphere(50, 32, 64);
  TriMesh soup;
  soup.vertices = ball.vertices;
  for (std::size_t i = 0; i < ball.triangles.size(); ++i)
    if (i % 23 != 0) soup.triangles.push_back(ball.triangles[i]);  // ~4 % of the triangles missing
  for (std::size_t i = 0; i < ball.triangles.size(); i += 5)
    soup.triangles.push_back(ball.triangles[i]);  // duplicates
  WindingNumber w(soup);
  int right = 0, total = 0;
  for (const Vec3& q : probes()) {
    if (std::abs(norm(q) - 50) < 5) continue;
    ++total;
    bool inside = w(q) > 0.5;
    right += inside == (norm(q) < 50);
    EXPECT_NEAR(w(q), WindingNumber::brute_force(soup, q), 0.05);
  }
  EXPECT_EQ(right, total);
}

}  // namespace
}  // namespace sherd
