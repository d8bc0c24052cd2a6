#include "sherd/fracture/voronoi.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <map>
#include <numbers>

#include "sherd/base/errors.h"
#include "sherd/fracture/sphere.h"

namespace sherd {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr int kSeeds = 1000;

using Key = std::array<double, 3>;
Key key(const Vec3& v) { return {v.x, v.y, v.z}; }

// Cell counts spread over 2..1000, small ones often (they are the tricky ones).
int cells_for_seed(int seed) { return seed % 4 == 0 ? 2 + seed % 13 : 2 + (seed * 7919) % 999; }

void for_each_pattern(const std::function<void(const Pattern&)>& check) {
  for (int seed = 0; seed < kSeeds; ++seed) {
    VoronoiOptions opt;
    opt.cells = cells_for_seed(seed);
    if (seed % 3 == 0) opt.rotation = "random";
    const Pattern p = voronoi_pattern(opt, static_cast<std::uint64_t>(seed));
    SCOPED_TRACE(testing::Message() << "seed " << seed << ", cells " << opt.cells);
    ASSERT_EQ(static_cast<int>(p.fragments.size()), opt.cells);
    check(p);
    if (testing::Test::HasFatalFailure()) return;
  }
}

double total_area(const std::vector<Fragment>& cells) {
  double sum = 0;
  for (const Fragment& f : cells) sum += spherical_polygon_area(f.outline);
  return sum;
}

// Every outline vertex is equidistant from the sites of the cells that share
// it, and no site is closer (the defining property of a Voronoi vertex).
void expect_voronoi_vertices(const std::vector<Fragment>& cells) {
  std::map<Key, std::vector<int>> sharing;
  for (int i = 0; i < static_cast<int>(cells.size()); ++i)
    for (const Vec3& v : cells[i].outline) sharing[key(v)].push_back(i);
  for (const auto& [k, owners] : sharing) {
    const Vec3 v{k[0], k[1], k[2]};
    ASSERT_GE(owners.size(), 2u);
    const double d0 = arc_length(v, cells[owners[0]].site);
    for (int o : owners) EXPECT_NEAR(arc_length(v, cells[o].site), d0, 1e-9);
    double nearest = -1;  // largest cosine over all sites = nearest site
    for (const Fragment& f : cells) nearest = std::max(nearest, dot(v, f.site));
    EXPECT_LE(nearest, std::cos(d0) + 1e-9);
  }
}

// Every directed edge of a cell is traversed backwards by exactly one
// neighbour: the cells tile the sphere with no gap or overlap along edges.
void expect_edges_matched(const std::vector<Fragment>& cells) {
  using Edge = std::pair<Key, Key>;
  std::vector<std::pair<Edge, int>> edges;
  for (int i = 0; i < static_cast<int>(cells.size()); ++i) {
    const auto& o = cells[i].outline;
    for (std::size_t k = 0; k < o.size(); ++k)
      edges.push_back({{key(o[k]), key(o[(k + 1) % o.size()])}, i});
  }
  std::sort(edges.begin(), edges.end());
  for (std::size_t k = 1; k < edges.size(); ++k)
    ASSERT_NE(edges[k - 1].first, edges[k].first) << "edge used twice";
  for (const auto& [edge, i] : edges) {
    const Edge back{edge.second, edge.first};
    auto it = std::lower_bound(edges.begin(), edges.end(), std::pair{back, -1});
    ASSERT_TRUE(it != edges.end() && it->first == back) << "cell " << i << " has an unmatched edge";
    const auto& nb = cells[i].neighbours;
    ASSERT_TRUE(std::find(nb.begin(), nb.end(), it->second) != nb.end());
  }
}

// The properties over 1000 seeds share two passes (generation dominates).
TEST(Voronoi, AreasSumToFourPiSitesInsideNeighboursSymmetric) {
  for_each_pattern([](const Pattern& p) {
    EXPECT_NEAR(total_area(p.fragments), 4 * kPi, 1e-9);
    const int n = static_cast<int>(p.fragments.size());
    for (int i = 0; i < n; ++i) {
      const Fragment& f = p.fragments[i];
      const double a = spherical_polygon_area(f.outline);
      EXPECT_GT(a, 0);
      EXPECT_LE(a, 2 * kPi + 1e-9);  // cells are convex
      EXPECT_TRUE(convex_polygon_contains(f.outline, f.site));
      EXPECT_NEAR(norm(f.site), 1, 1e-12);
      for (std::size_t k = 0; k < f.outline.size(); ++k) {
        EXPECT_NEAR(norm(f.outline[k]), 1, 1e-12);
        EXPECT_LT(arc_length(f.outline[k], f.outline[(k + 1) % f.outline.size()]), kPi - 1e-6);
      }
      for (int j : f.neighbours) {
        ASSERT_TRUE(j >= 0 && j < n && j != i);
        const auto& back = p.fragments[j].neighbours;
        EXPECT_TRUE(std::find(back.begin(), back.end(), i) != back.end()) << i << " -> " << j;
      }
    }
  });
}

TEST(Voronoi, VerticesEquidistantAndEdgesMatched) {
  for_each_pattern([](const Pattern& p) {
    expect_voronoi_vertices(p.fragments);
    expect_edges_matched(p.fragments);
  });
}

TEST(Voronoi, SameSeedSameBits) {
  for (std::uint64_t seed : {0u, 1u, 77u, 123456u}) {
    VoronoiOptions opt;
    opt.cells = 40;
    opt.rotation = "random";
    const Pattern a = voronoi_pattern(opt, seed), b = voronoi_pattern(opt, seed);
    ASSERT_EQ(a.fragments.size(), b.fragments.size());
    for (std::size_t i = 0; i < a.fragments.size(); ++i) {
      EXPECT_EQ(a.fragments[i].outline, b.fragments[i].outline);
      EXPECT_EQ(a.fragments[i].site, b.fragments[i].site);
      EXPECT_EQ(a.fragments[i].neighbours, b.fragments[i].neighbours);
    }
    EXPECT_EQ(a.parameters, b.parameters);
    EXPECT_NE(voronoi_pattern(opt, seed + 1).fragments[0].site, a.fragments[0].site);
  }
}

TEST(Voronoi, TwoCellsAreHemispheres) {
  VoronoiOptions opt;
  opt.cells = 2;
  const Pattern p = voronoi_pattern(opt, 5);
  ASSERT_EQ(p.fragments.size(), 2u);
  for (int i = 0; i < 2; ++i) {
    EXPECT_NEAR(spherical_polygon_area(p.fragments[i].outline), 2 * kPi, 1e-12);
    EXPECT_EQ(p.fragments[i].neighbours, std::vector<int>{1 - i});
    EXPECT_TRUE(convex_polygon_contains(p.fragments[i].outline, p.fragments[i].site));
  }
  expect_voronoi_vertices(p.fragments);
}

TEST(Voronoi, ThreeCellsAreLunes) {
  VoronoiOptions opt;
  opt.cells = 3;
  const Pattern p = voronoi_pattern(opt, 9);
  ASSERT_EQ(p.fragments.size(), 3u);
  const Vec3& s0 = p.fragments[0].site;
  const Vec3 axis = normalized(cross(p.fragments[1].site - s0, p.fragments[2].site - s0));
  for (const Fragment& f : p.fragments) {
    EXPECT_EQ(f.neighbours.size(), 2u);
    int poles = 0;
    for (const Vec3& v : f.outline) poles += std::abs(std::abs(dot(v, axis)) - 1) < 1e-12;
    EXPECT_EQ(poles, 2);
  }
  EXPECT_NEAR(total_area(p.fragments), 4 * kPi, 1e-12);
  expect_voronoi_vertices(p.fragments);
  expect_edges_matched(p.fragments);
}

TEST(Voronoi, SitesOnOneCircleGiveLunes) {
  for (double height : {0.0, 0.6}) {
    std::vector<Vec3> sites;
    const double r = std::sqrt(1 - height * height);
    for (double phi : {0.1, 1.0, 2.5, 3.0, 4.4, 5.9})
      sites.push_back({r * std::cos(phi), r * std::sin(phi), height});
    const auto cells = spherical_voronoi(sites);
    EXPECT_NEAR(total_area(cells), 4 * kPi, 1e-12);
    expect_voronoi_vertices(cells);
    expect_edges_matched(cells);
    for (const Fragment& f : cells) EXPECT_TRUE(convex_polygon_contains(f.outline, f.site));
  }
}

TEST(Voronoi, CoCircularCubeCornersShareMergedVertices) {
  // The hull of a cube's corners has square faces: four sites per circle.
  for (double jitter : {0.0, 1e-14, 1e-13, 2e-12}) {
    std::vector<Vec3> sites;
    int k = 0;
    for (int x : {-1, 1})
      for (int y : {-1, 1})
        for (int z : {-1, 1})
          sites.push_back(normalized({x + jitter * (k++ % 3), y * 1.0, z * 1.0}));
    const auto cells = spherical_voronoi(sites);
    ASSERT_EQ(cells.size(), 8u);
    for (const Fragment& f : cells) {
      EXPECT_EQ(f.outline.size(), 3u);
      EXPECT_EQ(f.neighbours.size(), 3u);
      EXPECT_NEAR(spherical_polygon_area(f.outline), kPi / 2, 1e-9);
    }
    expect_voronoi_vertices(cells);
    expect_edges_matched(cells);
  }
}

TEST(Voronoi, RotationIsAppliedToSitesAndOutlines) {
  VoronoiOptions opt;
  opt.cells = 12;
  const Pattern plain = voronoi_pattern(opt, 3);
  opt.rotation_degrees = {0, 0, 90};
  const Pattern turned = voronoi_pattern(opt, 3);
  for (std::size_t i = 0; i < plain.fragments.size(); ++i) {
    const Vec3 s = plain.fragments[i].site, t = turned.fragments[i].site;
    EXPECT_NEAR(t.x, -s.y, 1e-15);
    EXPECT_NEAR(t.y, s.x, 1e-15);
    EXPECT_NEAR(t.z, s.z, 1e-15);
  }
  opt.rotation = "random";
  opt.rotation_degrees = {};
  const Pattern random = voronoi_pattern(opt, 3);
  const Mat3 r = random.rotation;
  const Mat3 i = r * transpose(r);
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) EXPECT_NEAR(i.m[a][b], a == b, 1e-12);
  EXPECT_EQ(plain.rotation.m[0][0], 1.0);
  EXPECT_NEAR(distance(random.fragments[0].site, r * plain.fragments[0].site), 0, 1e-14);
}

TEST(Voronoi, OutOfRangeCellCountIsAConfigError) {
  for (int cells : {1, 1001, 0, -3}) {
    VoronoiOptions opt;
    opt.cells = cells;
    try {
      voronoi_pattern(opt, 1);
      FAIL() << "no error for " << cells;
    } catch (const ConfigError& e) {
      EXPECT_EQ(std::string(e.what()),
                fmt::format("pattern.pieces = {} is out of range: use 2 to 1000", cells));
    }
  }
  VoronoiOptions bad;
  bad.rotation = "spin";
  EXPECT_THROW(voronoi_pattern(bad, 1), ConfigError);
}

TEST(Voronoi, ParametersRecordTheOptions) {
  VoronoiOptions opt;
  opt.cells = 7;
  const Pattern p = voronoi_pattern(opt, 42);
  EXPECT_EQ(p.kind, "voronoi");
  EXPECT_EQ(p.seed, 42u);
  EXPECT_EQ(p.parameters.at("cells"), 7);
  EXPECT_EQ(p.parameters.at("rotation"), "none");
}

}  // namespace
}  // namespace sherd
