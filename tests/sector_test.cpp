#include "sherd/puzzle/sector.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <numbers>
#include <utility>

#include "sherd/base/errors.h"
#include "sherd/base/rng.h"
#include "sherd/fracture/hierarchical.h"
#include "sherd/fracture/sphere.h"
#include "sherd/fracture/voronoi.h"
#include "sherd/mesh/measure.h"
#include "sherd/puzzle/cap_triangulation.h"

namespace sherd {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180;

Vec3 from_polar(double colatitude, double longitude) {
  return {std::sin(colatitude) * std::cos(longitude), std::sin(colatitude) * std::sin(longitude),
          std::cos(colatitude)};
}

//! Area by Gauss-Bonnet (2 pi minus the turning angles), independent of any triangulation.
double gauss_bonnet_area(const std::vector<Vec3>& p) {
  double turning = 0;
  const std::size_t n = p.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3 &a = p[(i + n - 1) % n], &b = p[i], &c = p[(i + 1) % n];
    const Vec3 t_in = normalized(cross(cross(a, b), b));   // direction of travel arriving at b
    const Vec3 t_out = normalized(cross(cross(b, c), b));  // direction leaving b, toward c
    turning += std::atan2(dot(b, cross(t_in, t_out)), dot(t_in, t_out));
  }
  return 2 * kPi - turning;
}

//! Every directed edge used once and its reverse once: closed, edge-manifold, consistently
//! oriented.
int bad_edges(const TriMesh& m) {
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> count;
  for (const auto& t : m.triangles)
    for (int k = 0; k < 3; ++k) ++count[{t[k], t[(k + 1) % 3]}];
  int bad = 0;
  for (const auto& [e, c] : count)
    if (c != 1 || count.count({e.second, e.first}) == 0 || count.at({e.second, e.first}) != 1)
      ++bad;
  return bad;
}

std::vector<Vec3> octant() { return {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}; }

std::vector<Vec3> hemisphere(int k) {
  std::vector<Vec3> p;
  for (int i = 0; i < k; ++i) p.push_back(from_polar(kPi / 2, 2 * kPi * i / k));
  return p;
}

std::vector<Vec3> lune(double alpha) {
  return {{0, 0, 1}, from_polar(kPi / 2, 0), {0, 0, -1}, from_polar(kPi / 2, alpha)};
}

//! Vertices at random longitudes on a small circle: convex like a Voronoi cell (or, past the
//! equator, its complement).
std::vector<Vec3> convex_cell(Rng& rng, double radius) {
  const int k = 3 + static_cast<int>(rng.below(8));
  std::vector<double> lon;
  for (int i = 0; i < k; ++i) lon.push_back(2 * kPi * (i + 0.8 * rng.uniform()) / k);
  const Mat3 r = rng.rotation();
  std::vector<Vec3> p;
  for (double l : lon) p.push_back(r * from_polar(radius, l));
  return p;
}

//! A circle of radius 30 degrees whose vertices are pushed in and out and along it.
std::vector<Vec3> ragged_star(Rng& rng, int k) {
  std::vector<Vec3> p;
  for (int i = 0; i < k; ++i)
    p.push_back(from_polar((30 + 12 * rng.signed_unit()) * kDeg,
                           2 * kPi * (i + 0.3 * rng.signed_unit()) / k));
  return p;
}

//! A comb (not star-shaped) drawn in the gnomonic plane around +z, where lines are great circles.
std::vector<Vec3> comb(int teeth, double tilt) {
  std::vector<std::pair<double, double>> q{{-1, -0.4}, {1, -0.4}};
  const double w = 2.0 / (2 * teeth - 1);
  for (int i = teeth - 1; i >= 0; --i) {
    const double x1 = -1 + (2 * i + 1) * w, x0 = -1 + 2 * i * w;
    q.push_back({x1, 1.2});
    q.push_back({x0, 1.2});
    if (i > 0) {
      q.push_back({x0, 0});
      q.push_back({x0 - w, 0});
    }
  }
  std::vector<Vec3> p;
  for (auto [x, y] : q) p.push_back(normalized(Vec3{x, y + tilt, 1}));
  return p;
}

double far_cap_min_radius(const TriMesh& m, const SectorGeometry& g) {
  // Sample every far-cap triangle densely: an independent check of far_radius_for.
  const auto n = static_cast<std::uint32_t>(g.cap_directions.size());
  double best = 1e300;
  for (const auto& t : m.triangles) {
    if (t[0] < n || t[1] < n || t[2] < n) continue;
    const Vec3 &a = m.vertices[t[0]], &b = m.vertices[t[1]], &c = m.vertices[t[2]];
    for (int i = 0; i <= 20; ++i)
      for (int j = 0; i + j <= 20; ++j)
        best = std::min(best, norm(a + (b - a) * (i / 20.0) + (c - a) * (j / 20.0)));
  }
  return best;
}

void check_sector(const std::vector<Vec3>& outline, const std::string& what,
                  double max_edge_deg = 15) {
  SCOPED_TRACE(what);
  SectorOptions opt;
  opt.r_near = 20;
  opt.max_cap_edge_deg = max_edge_deg;
  SectorGeometry g = sector_geometry(outline, opt);
  ASSERT_EQ(g.outline_size, static_cast<int>(outline.size()));
  for (std::size_t i = 0; i < outline.size(); ++i)
    EXPECT_NEAR(distance(g.cap_directions[i], outline[i]), 0, 1e-12);
  const double artefact_radius = 150;
  g.r_far = far_radius_for(g, artefact_radius);
  TriMesh m = sector_mesh(g);
  EXPECT_EQ(bad_edges(m), 0);
  // No flipped cap triangle: each one turns left seen from outside.
  double cap_area = 0;
  for (const auto& t : g.cap_triangles) {
    const Vec3 &a = g.cap_directions[t[0]], &b = g.cap_directions[t[1]],
               &c = g.cap_directions[t[2]];
    EXPECT_GT(orient(a, b, c), 0);
    cap_area += solid_angle(a, b, c);
  }
  const double area = gauss_bonnet_area(outline);
  EXPECT_NEAR(cap_area, area, 1e-9) << "the cap triangles must cover the outline exactly once";
  const double volume = signed_volume(m);
  EXPECT_NEAR(volume, sector_mesh_volume(g), 1e-9 * volume);
  // The flat caps lie between radius d * r and r of the true spherical caps.
  const double shells = std::pow(g.r_far, 3) - std::pow(g.r_near, 3);
  const double analytic = area / 3 * shells;
  const double d = min_cap_plane_distance(g);
  EXPECT_LE(volume, analytic * (1 + 1e-12));
  EXPECT_GE(volume, analytic * d * d * d * (1 - 1e-12));
  EXPECT_GE(far_cap_min_radius(m, g), artefact_radius * (1 - 1e-9));
}

TEST(Sector, Octant) { check_sector(octant(), "octant"); }

TEST(Sector, OctantVolumeConvergesToCone) {
  SectorOptions opt;
  opt.r_near = 10;
  opt.r_far = 100;
  opt.max_cap_edge_deg = 3;
  // With Steiner points everywhere but along the three 90-degree edges the
  // volume is within a few per cent of the cone shell's.
  SectorGeometry g = sector_geometry(octant(), opt);
  const double analytic = kPi / 2 / 3 * (1e6 - 1e3);
  EXPECT_NEAR(signed_volume(sector_mesh(g)) / analytic, 1, 0.06);
}

TEST(Sector, Hemispheres) {
  for (int k : {3, 4, 8, 36}) check_sector(hemisphere(k), "hemisphere " + std::to_string(k));
}

TEST(Sector, ShortOutlineEdgesGiveShortCapEdges) {
  SectorGeometry g = sector_geometry(hemisphere(36), SectorOptions{});
  for (const auto& t : g.cap_triangles)
    for (int k = 0; k < 3; ++k) {
      const Vec3 &a = g.cap_directions[t[k]], &b = g.cap_directions[t[(k + 1) % 3]];
      EXPECT_LE(std::atan2(norm(cross(a, b)), dot(a, b)), 15 * kDeg + 1e-9);
    }
}

TEST(Sector, Lunes) {
  for (double alpha : {60.0, 120.0, 170.0})
    check_sector(lune(alpha * kDeg), "lune " + std::to_string(alpha));
}

TEST(Sector, ConvexCells) {
  Rng rng(7);
  for (int i = 0; i < 200; ++i) {
    const double radius = rng.uniform(2, 100) * kDeg;
    check_sector(convex_cell(rng, radius), "convex cell " + std::to_string(i));
  }
}

TEST(Sector, RaggedStarShaped) {
  Rng rng(11);
  for (int i = 0; i < 50; ++i)
    check_sector(ragged_star(rng, 40 + 8 * i), "ragged " + std::to_string(i));
}

TEST(Sector, CombIsNotStarShaped) {
  for (int teeth : {2, 3, 6}) check_sector(comb(teeth, 0.0), "comb " + std::to_string(teeth));
  check_sector(comb(4, 0.5), "tilted comb", 5);
}

TEST(Sector, RejectsBadOutlines) {
  EXPECT_THROW(sector_geometry({{1, 0, 0}, {0, 1, 0}}, SectorOptions{}), GeometryError);
  EXPECT_THROW(sector_geometry({{1, 0, 0}, {-1, 0, 0}, {0, 0, 1}}, SectorOptions{}), GeometryError);
  // A bow tie crosses itself: its last ear is flipped.
  EXPECT_THROW(sector_geometry({normalized(Vec3{-1, -1, 2}), normalized(Vec3{1, 1, 2}),
                                normalized(Vec3{1, -1, 2}), normalized(Vec3{-1, 1, 2})},
                               SectorOptions{}),
               GeometryError);
}

//! Distance from x to the fracture surface: the wall wedges (plane through O
//! and an outline edge, between the edge's two radial lines).
double fracture_distance(const std::vector<Vec3>& p, const Vec3& x) {
  double best = 1e300;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec3 &a = p[i], &b = p[(i + 1) % p.size()];
    const Vec3 n = normalized(cross(a, b));
    const Vec3 xp = x - n * dot(x, n);
    if (dot(cross(a, xp), n) >= 0 && dot(cross(xp, b), n) >= 0)
      best = std::min(best, std::abs(dot(x, n)));
    for (const Vec3* e : {&a, &b})
      best = std::min(best, dot(x, *e) > 0 ? norm(x - *e * dot(x, *e)) : norm(x));
  }
  return best;
}

//! Inside a closed convex outward-oriented mesh: behind every face plane.
bool inside_convex(const TriMesh& m, const Vec3& x) {
  for (const auto& t : m.triangles) {
    const Vec3 &a = m.vertices[t[0]], &b = m.vertices[t[1]], &c = m.vertices[t[2]];
    if (dot(cross(b - a, c - a), x - a) > 0) return false;
  }
  return true;
}

TriMesh post_mesh(const std::vector<Vec3>& post) {
  TriMesh m;
  m.vertices = post;
  const auto s = static_cast<std::uint32_t>(post.size() / 2);
  for (std::uint32_t j = 1; j + 1 < s; ++j) {
    m.triangles.push_back({0, j + 1, j});
    m.triangles.push_back({s, s + j, s + j + 1});
  }
  for (std::uint32_t j = 0; j < s; ++j) {
    const std::uint32_t k = (j + 1) % s;
    m.triangles.push_back({j, k, s + k});
    m.triangles.push_back({j, s + k, s + j});
  }
  return m;
}

void check_constant_gap(const std::vector<Vec3>& outline, const std::string& what) {
  SCOPED_TRACE(what);
  SectorOptions opt;
  opt.r_near = 20;
  SectorGeometry g = sector_geometry(outline, opt);
  const double artefact_radius = 150, kerf = 3, h = kerf / 2;
  g.r_far = far_radius_for(g, artefact_radius);
  std::vector<TriMesh> cutters;
  for (const auto& slab : kerf_slabs(outline, g.r_near, g.r_far, kerf)) {
    cutters.push_back(slab_mesh(slab));
    EXPECT_EQ(bad_edges(cutters.back()), 0);
    EXPECT_GT(signed_volume(cutters.back()), 0);
  }
  for (const auto& post : kerf_posts(outline, g.r_near, g.r_far, kerf)) {
    cutters.push_back(post_mesh(post));
    EXPECT_EQ(bad_edges(cutters.back()), 0);
    EXPECT_GT(signed_volume(cutters.back()), 0);
  }
  const double slack =
      h * (1 / std::cos(kPi / 12) - 1);  // the posts are 12-gons around round corners
  Rng rng(5);
  int near_kept = 0, far_cut = 0, near_samples = 0;
  for (int i = 0; i < 20000; ++i) {
    // A point of the sector: a random cap triangle, a random direction in it, a random radius.
    const auto& t = g.cap_triangles[rng.below(g.cap_triangles.size())];
    double u = rng.uniform(), v = rng.uniform();
    if (u + v > 1) u = 1 - u, v = 1 - v;
    const Vec3 &a = g.cap_directions[t[0]], &b = g.cap_directions[t[1]],
               &c = g.cap_directions[t[2]];
    const Vec3 dir = normalized(a + (b - a) * u + (c - a) * v);
    const Vec3 x = dir * rng.uniform(g.r_near + 3 * kerf, artefact_radius);
    const double dist = fracture_distance(outline, x);
    bool cut = false;
    for (const auto& m : cutters) cut = cut || inside_convex(m, x);
    if (dist < h * (1 - 1e-9)) {
      ++near_samples;
      near_kept += !cut;
    }
    if (dist > (h + slack) * (1 + 1e-9)) far_cut += cut;
  }
  EXPECT_GT(near_samples, 20) << "the test must sample the gap";
  EXPECT_EQ(near_kept, 0) << "material within kerf/2 of a fracture line stays";
  EXPECT_EQ(far_cut, 0) << "material farther than kerf/2 from every fracture line is cut";
}

TEST(Kerf, GapIsConstantAlongConvexOutlines) {
  check_constant_gap(octant(), "octant");
  Rng rng(3);
  for (int i = 0; i < 5; ++i)
    check_constant_gap(convex_cell(rng, 40 * kDeg), "cell " + std::to_string(i));
}

TEST(Kerf, GapIsConstantAlongRaggedOutlines) {
  Rng rng(13);
  check_constant_gap(ragged_star(rng, 60), "ragged star");
  check_constant_gap(comb(3, 0.2), "comb");
}

TEST(Kerf, PostsOnlyAtReflexCorners) {
  EXPECT_TRUE(kerf_posts(octant(), 10, 100, 1).empty());
  // The comb turns right at the foot of every gap between teeth: 2 per gap.
  EXPECT_EQ(kerf_posts(comb(4, 0), 10, 100, 1).size(), 6u);
}

//! Sectors of every fragment of real patterns: closed, oriented, the caps
//! cover each fragment exactly (area from the fracture stage's kernel).
void check_pattern(const Pattern& pattern, const std::string& what) {
  SCOPED_TRACE(what);
  SectorOptions opt;
  opt.r_near = 30;
  double total = 0;
  for (std::size_t i = 0; i < pattern.fragments.size(); ++i) {
    const auto& outline = pattern.fragments[i].outline;
    SectorGeometry g = sector_geometry(outline, opt);
    g.r_far = far_radius_for(g, 200);
    TriMesh m = sector_mesh(g);
    ASSERT_EQ(bad_edges(m), 0) << "fragment " << i;
    double cap_area = 0;
    for (const auto& t : g.cap_triangles) {
      const Vec3 &a = g.cap_directions[t[0]], &b = g.cap_directions[t[1]],
                 &c = g.cap_directions[t[2]];
      ASSERT_GT(orient(a, b, c), 0) << "fragment " << i;
      cap_area += solid_angle(a, b, c);
    }
    EXPECT_NEAR(cap_area, spherical_polygon_area(outline), 1e-9) << "fragment " << i;
    EXPECT_NEAR(signed_volume(m), sector_mesh_volume(g), 1e-9 * signed_volume(m));
    total += cap_area;
  }
  EXPECT_NEAR(total, 4 * kPi, 1e-6);
}

TEST(SectorOnPatterns, VoronoiFromTwoToAThousandCells) {
  for (int cells : {2, 3, 4, 5, 16, 100, 1000}) {
    VoronoiOptions opt;
    opt.cells = cells;
    for (std::uint64_t seed : {1u, 2u, 3u})
      check_pattern(voronoi_pattern(opt, seed), "voronoi " + std::to_string(cells));
  }
}

TEST(SectorOnPatterns, HierarchicalRaggedFragments) {
  HierarchicalOptions opt;
  for (std::uint64_t seed = 1; seed <= 4; ++seed)
    check_pattern(hierarchical_pattern(opt, seed), "fig 10 seed " + std::to_string(seed));
  opt.curve.amplitude = 0.4;  // Fig. 6e-like: ragged
  opt.curve.jitter = 0.1;
  for (std::uint64_t seed = 1; seed <= 4; ++seed)
    check_pattern(hierarchical_pattern(opt, seed), "ragged seed " + std::to_string(seed));
  opt.pieces = 2;
  check_pattern(hierarchical_pattern(opt, 1), "two halves");
  opt.pieces = 3;
  check_pattern(hierarchical_pattern(opt, 1), "three");
}

}  // namespace
}  // namespace sherd
