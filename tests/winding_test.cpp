#include "sherd/mesh/winding.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "shell_fixtures.h"
#include "sherd/base/rng.h"
#include "sherd/mesh/raycast.h"
#include "sherd/mesh/winding_band.h"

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

// The grid points within `reach` of the soup's triangles, `spacing` apart, joined to their band
// neighbours (what the level set hands over).
std::vector<BandPoint> band_of(const TriMesh& soup, double spacing, double reach) {
  const Bvh bvh = build_bvh(soup);
  const Box box = bounding_box(soup);
  std::map<std::array<int, 3>, std::int32_t> index;
  std::vector<BandPoint> band;
  const auto lo = [&](double v) { return static_cast<int>(std::floor((v - reach) / spacing)); };
  const auto hi = [&](double v) { return static_cast<int>(std::ceil((v + reach) / spacing)); };
  for (int i = lo(box.min.x); i <= hi(box.max.x); ++i)
    for (int j = lo(box.min.y); j <= hi(box.max.y); ++j)
      for (int k = lo(box.min.z); k <= hi(box.max.z); ++k) {
        const Vec3 p{i * spacing, j * spacing, k * spacing};
        const double d = distance_to_surface(bvh, p);
        if (d >= reach) continue;
        index[{i, j, k}] = static_cast<std::int32_t>(band.size());
        BandPoint b;
        b.p = p;
        b.distance = static_cast<float>(d);
        band.push_back(b);
      }
  for (const auto& [c, at] : index)
    for (int k = 0; k < 3; ++k) {
      std::array<int, 3> n = c;
      ++n[static_cast<std::size_t>(k)];
      if (auto it = index.find(n); it != index.end())
        band[static_cast<std::size_t>(at)].next[k] = it->second;
    }
  return band;
}

TriMesh merged(const TriMesh& a, const TriMesh& b) {
  TriMesh m = a;
  const auto base = static_cast<std::uint32_t>(m.vertices.size());
  m.vertices.insert(m.vertices.end(), b.vertices.begin(), b.vertices.end());
  for (auto t : b.triangles) m.triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
  return m;
}

// Every band point's inside as the winding number tells it point by point.
void expect_as_every_point(const TriMesh& soup, const std::vector<BandPoint>& band,
                           const BandInside& got) {
  const WindingNumber w(soup);
  ASSERT_EQ(got.inside.size(), band.size());
  std::size_t wrong = 0;
  for (std::size_t i = 0; i < band.size(); ++i) wrong += got.inside[i] != (w(band[i].p) > 0.5);
  EXPECT_EQ(wrong, 0u) << "of " << band.size() << " band points";
}

TEST(WindingBand, ClosedPartsThroughEachOtherNeedAFewEvaluations) {
  // Two balls through each other (winding number 2 where they overlap), and a third inside out
  // beside them (-1 inside it): closed as chains, so a few samples per region tell the inside.
  TriMesh soup = merged(uv_sphere(20, 16, 32, {-8, 0, 0}), uv_sphere(16, 16, 32, {10, 3, 0}));
  TriMesh flipped = uv_sphere(8, 8, 16, {0, 40, 0});
  for (auto& t : flipped.triangles) std::swap(t[1], t[2]);
  soup = merged(soup, flipped);
  ASSERT_TRUE(closed_as_chain(soup));
  const std::vector<BandPoint> band = band_of(soup, 1.0, 3.0);
  const BandInside got = winding_band_inside(soup, band, 1.0);
  expect_as_every_point(soup, band, got);
  EXPECT_GT(std::count(got.inside.begin(), got.inside.end(), 1), 1000);
  EXPECT_LT(got.evaluations, band.size() / 20) << got.regions << " regions";
}

TEST(WindingBand, AnOpenSoupIsEvaluatedAtEveryPoint) {
  TriMesh ball = uv_sphere(20, 16, 32);
  ball.triangles.erase(ball.triangles.begin() + 40);  // a hole: the winding number is no integer
  ASSERT_FALSE(closed_as_chain(ball));
  const std::vector<BandPoint> band = band_of(ball, 1.0, 3.0);
  const BandInside got = winding_band_inside(ball, band, 1.0);
  expect_as_every_point(ball, band, got);
  EXPECT_EQ(got.evaluations, band.size());
}

TEST(WindingBand, ChainsCloseAcrossSplitVerticesAndNonManifoldEdges) {
  TriMesh ball = uv_sphere(20, 8, 16);
  EXPECT_TRUE(closed_as_chain(ball));
  // Every triangle its own vertices (an STL soup): welded by position, still closed.
  TriMesh soup;
  for (const auto& t : ball.triangles) {
    const auto base = static_cast<std::uint32_t>(soup.vertices.size());
    for (int k = 0; k < 3; ++k)
      soup.vertices.push_back(ball.vertices[t[static_cast<std::size_t>(k)]]);
    soup.triangles.push_back({base, base + 1, base + 2});
  }
  EXPECT_TRUE(closed_as_chain(soup));
  // The ball twice over (every edge used four times: non-manifold): closed.
  EXPECT_TRUE(closed_as_chain(merged(ball, ball)));
  // A fin on the ball: open.
  TriMesh fin = ball;
  const auto t = fin.triangles[5];
  fin.vertices.push_back(fin.vertices[t[0]] * 1.3);
  fin.triangles.push_back({t[0], t[1], static_cast<std::uint32_t>(fin.vertices.size() - 1)});
  EXPECT_FALSE(closed_as_chain(fin));
  // ... that closes when the fin is set apart, unlike a hole.
  const auto loose = loose_triangles(fin);
  ASSERT_TRUE(loose);
  EXPECT_EQ(std::count(loose->begin(), loose->end(), 1), 1);
  EXPECT_TRUE(loose->back());
  TriMesh holed = ball;
  holed.triangles.erase(holed.triangles.begin() + 7);
  EXPECT_FALSE(loose_triangles(holed));
}

TEST(WindingBand, AFinIsAddedAtEveryPointAndTheRestToldByRegion) {
  // A ball with a fin hanging on one edge, as a repair can leave a non-manifold scan.
  TriMesh soup = uv_sphere(20, 16, 32);
  const auto t = soup.triangles[40];
  soup.vertices.push_back(soup.vertices[t[0]] * 1.4);
  soup.triangles.push_back({t[0], t[1], static_cast<std::uint32_t>(soup.vertices.size() - 1)});
  ASSERT_FALSE(closed_as_chain(soup));
  const std::vector<BandPoint> band = band_of(soup, 1.0, 3.0);
  const BandInside got = winding_band_inside(soup, band, 1.0);
  expect_as_every_point(soup, band, got);
  EXPECT_LT(got.evaluations, band.size() / 20) << got.regions << " regions";
}

}  // namespace
}  // namespace sherd
