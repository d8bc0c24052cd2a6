#include "sherd/search/metrics.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>

#include "mesh_fixtures.h"
#include "sherd/fracture/sphere.h"
#include "sherd/fracture/spherical_polygon.h"
#include "sherd/fracture/voronoi.h"
#include "sherd/mesh/measure.h"
#include "sherd/mesh/topology.h"

namespace sherd {
namespace {

constexpr double kPi = std::numbers::pi;

// A UV sphere of radius r (outward, or inward when `inward`), appended to m.
void add_sphere(TriMesh& m, double r, bool inward, int lat = 40, int lon = 80) {
  auto base = static_cast<std::uint32_t>(m.vertices.size());
  m.vertices.push_back({0, 0, r});
  for (int i = 1; i < lat; ++i)
    for (int j = 0; j < lon; ++j) {
      double th = kPi * i / lat, ph = 2 * kPi * j / lon;
      m.vertices.push_back(
          {r * std::sin(th) * std::cos(ph), r * std::sin(th) * std::sin(ph), r * std::cos(th)});
    }
  m.vertices.push_back({0, 0, -r});
  auto v = [&](int i, int j) { return base + 1 + (i - 1) * lon + (j % lon); };
  auto tri = [&](std::uint32_t a, std::uint32_t b, std::uint32_t c) {
    m.triangles.push_back(inward ? std::array<std::uint32_t, 3>{a, c, b}
                                 : std::array<std::uint32_t, 3>{a, b, c});
  };
  const auto south = static_cast<std::uint32_t>(m.vertices.size() - 1);
  for (int j = 0; j < lon; ++j) {
    tri(base, v(1, j), v(1, j + 1));
    tri(south, v(lat - 1, j + 1), v(lat - 1, j));
    for (int i = 1; i + 1 < lat; ++i) {
      tri(v(i, j), v(i + 1, j), v(i + 1, j + 1));
      tri(v(i, j), v(i + 1, j + 1), v(i, j + 1));
    }
  }
}

TriMesh sphere_shell() {
  TriMesh m;
  add_sphere(m, 100, false);
  add_sphere(m, 90, true);
  return m;
}

Pattern hemispheres() {
  Pattern p;
  p.kind = "test";
  Fragment north{{{1, 0, 0}, {0, 1, 0}, {-1, 0, 0}, {0, -1, 0}}, {0, 0, 1}, {1}};
  Fragment south{reversed(north.outline), {0, 0, -1}, {0}};
  p.fragments = {north, south};
  return p;
}

TEST(Metrics, MinWidthOfKnownShapes) {
  EXPECT_NEAR(min_width({{0, 0}, {3, 0}, {3, 1}, {0, 1}, {1.5, 0.5}}), 1.0, 1e-6);
  // Equilateral triangle of side 2: the width is its height.
  EXPECT_NEAR(min_width({{0, 0}, {2, 0}, {1, std::sqrt(3.0)}}), std::sqrt(3.0), 1e-6);
  std::vector<std::pair<double, double>> circle;
  for (int k = 0; k < 720; ++k)
    circle.push_back({5 * std::cos(k * kPi / 360), 5 * std::sin(k * kPi / 360)});
  EXPECT_NEAR(min_width(circle), 10.0, 1e-3);
  EXPECT_EQ(min_width({{0, 0}, {1, 1}}), 0.0);
}

TEST(Metrics, EulerDegreesRoundTrip) {
  for (Vec3 a : {Vec3{10, 20, 30}, Vec3{-170, 45, 5}, Vec3{0, 0, 0}, Vec3{33, -80, 120}}) {
    Mat3 q = rotation_from_euler_degrees(a), r = rotation_from_euler_degrees(euler_degrees(q));
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) EXPECT_NEAR(q.m[i][j], r.m[i][j], 1e-12);
  }
}

TEST(Metrics, HemisphereOfASphereShell) {
  TriMesh shell = sphere_shell();
  Bvh bvh = build_bvh(shell);
  ShellGrid grid = make_shell_grid(shell, bvh, 32);
  MetricOptions opt;
  PuzzleMetrics m = measure_metrics(hemispheres(), shell, bvh, grid, opt);
  ASSERT_EQ(m.pieces.size(), 2u);
  TriMesh outer;
  add_sphere(outer, 100, false);
  const double outer_area = surface_area(outer);
  for (const auto& p : m.pieces) {
    SCOPED_TRACE(p.centre.z);
    EXPECT_NEAR(p.outer_area, outer_area / 2,
                1e-6 * outer_area);  // the equator is a ring of the mesh
    EXPECT_NEAR(p.size_across, 200 * std::cos(kPi / 80), 1e-5);  // the equator: a regular 80-gon
    EXPECT_EQ(p.components, 1);
    EXPECT_EQ(p.magnets_fit, 1);
    EXPECT_GT(p.roundness, 0.95);
  }
  EXPECT_NEAR(m.pieces[0].centre.z, 1, 1e-9);
  EXPECT_NEAR(m.area_cv, 0, 1e-6);
  EXPECT_TRUE(m.pass) << m.reasons.front();
}

TEST(Metrics, ExactCheckRejectsAPieceLargerThanThePrintBed) {
  // Each half of a 200 mm sphere lies on its flat face, 200 x 200 x 100 mm.
  TriMesh shell = sphere_shell();
  Bvh bvh = build_bvh(shell);
  ShellGrid grid = make_shell_grid(shell, bvh, 32);
  MetricOptions opt;
  opt.bed = Bed{150, 150, 150};
  PuzzleMetrics m = measure_metrics(hemispheres(), shell, bvh, grid, opt);
  EXPECT_FALSE(m.pass);
  EXPECT_TRUE(m.too_large);
  ASSERT_FALSE(m.reasons.empty());
  EXPECT_NE(m.reasons[0].find("larger than print.bed 150 x 150 x 150 mm"), std::string::npos)
      << m.reasons[0];
  opt.bed = Bed{300, 300, 300};
  m = measure_metrics(hemispheres(), shell, bvh, grid, opt);
  EXPECT_TRUE(m.pass) << m.reasons.front();
  ASSERT_TRUE(m.pieces[0].bed_fit);
  EXPECT_NEAR(m.pieces[0].bed_fit->width, 200, 1);
  EXPECT_NEAR(m.pieces[0].bed_fit->height, 100, 1);
}

TEST(Metrics, LocatorFindsEveryTriangleNearAWideCap) {
  VoronoiOptions v;
  v.cells = 16;
  const Pattern p = voronoi_pattern(v, 3);
  const PatternLocator loc(p, 4);
  std::vector<int> near;
  for (int k = 0; k < 40; ++k) {
    const Vec3 d = normalized(Vec3{std::sin(1.7 * k), std::cos(2.3 * k), std::sin(0.9 * k + 1)});
    const double radius = 0.05 + 0.04 * k;  // 3 to 93 degrees
    const double cr = std::cos(radius), sr = std::sin(radius);
    loc.near(d, cr, &near);
    ASSERT_TRUE(std::is_sorted(near.begin(), near.end()));
    for (int t = 0; t < static_cast<int>(loc.triangles().size()); ++t) {
      const auto& tri = loc.triangles()[static_cast<std::size_t>(t)];
      const double ct = tri.cos_radius, st = std::sqrt(std::max(0.0, 1 - ct * ct));
      if (dot(d, tri.centre) < cr * ct - sr * st + 1e-9) continue;  // the caps do not touch
      EXPECT_TRUE(std::binary_search(near.begin(), near.end(), t))
          << "triangle " << t << " of a cap of " << radius << " rad";
    }
  }
}

TEST(Metrics, ExactCheckClipsTrianglesWideAsSeenFromO) {
  // A coarse shell (the faerie's simplified faces span up to 84 degrees from O): every
  // triangle is clipped by every piece it crosses, so the areas add up to the surface's.
  TriMesh shell;
  add_sphere(shell, 100, false, 4, 6);
  add_sphere(shell, 90, true, 4, 6);
  Bvh bvh = build_bvh(shell);
  ShellGrid grid = make_shell_grid(shell, bvh, 32);
  VoronoiOptions v;
  v.cells = 12;
  const Pattern p = voronoi_pattern(v, 5);
  MetricOptions opt;
  const PuzzleMetrics m = measure_metrics(p, shell, bvh, grid, opt);
  TriMesh outer, inner;
  add_sphere(outer, 100, false, 4, 6);
  add_sphere(inner, 90, true, 4, 6);
  double out_area = 0, in_area = 0;
  for (const auto& piece : m.pieces) out_area += piece.outer_area, in_area += piece.inner_area;
  EXPECT_NEAR(out_area, surface_area(outer), 1e-6 * out_area);
  EXPECT_NEAR(in_area, surface_area(inner), 1e-6 * in_area);
}

TEST(Metrics, VoronoiAreasAddUpAndMatchSolidAngles) {
  TriMesh shell = sphere_shell();
  Bvh bvh = build_bvh(shell);
  ShellGrid grid = make_shell_grid(shell, bvh, 48);
  VoronoiOptions v;
  v.cells = 12;
  Pattern p = voronoi_pattern(v, 7);
  MetricOptions opt;
  PuzzleMetrics exact = measure_metrics(p, shell, bvh, grid, opt);
  PatternLocator loc(p, opt.locator_edge_deg);
  PuzzleMetrics est = estimate_metrics(p, loc, Mat3{}, grid, opt);
  TriMesh outer;
  add_sphere(outer, 100, false);
  double total = 0, total_inner = 0;
  for (std::size_t i = 0; i < p.fragments.size(); ++i) {
    const auto& f = p.fragments[i];
    total += exact.pieces[i].outer_area;
    total_inner += exact.pieces[i].inner_area;
    // The mesh is a little smaller than the sphere: compare with the solid angle to 1 %.
    EXPECT_NEAR(exact.pieces[i].outer_area, spherical_polygon_area(f.outline) * 1e4,
                0.01 * exact.pieces[i].outer_area);
    EXPECT_NEAR(est.pieces[i].outer_area, exact.pieces[i].outer_area,
                0.04 * exact.pieces[i].outer_area);
    EXPECT_NEAR(est.pieces[i].size_across, exact.pieces[i].size_across,
                0.03 * exact.pieces[i].size_across);
  }
  EXPECT_NEAR(total, surface_area(outer), 1e-6 * total);
  EXPECT_NEAR(est.outer_area, total, 1e-6 * total);  // every triangle is binned once
  TriMesh inner;
  add_sphere(inner, 90, true);
  EXPECT_NEAR(total_inner, surface_area(inner), 1e-6 * total_inner);
}

TEST(Metrics, StlMeasureMatchesTheClip) {
  // The northern hemisphere of the shell by hand: its outer and inner caps (no walls).
  TriMesh shell = sphere_shell();
  TriMesh piece;
  for (const auto& t : shell.triangles) {
    const Vec3 &a = shell.vertices[t[0]], &b = shell.vertices[t[1]], &c = shell.vertices[t[2]];
    if (a.z >= -1e-9 && b.z >= -1e-9 && c.z >= -1e-9) piece.triangles.push_back(t);
  }
  piece.vertices =
      shell.vertices;  // unused vertices of the south lie at z < 0: drop them from the hull
  TriMesh compact;
  std::vector<std::int64_t> map(piece.vertices.size(), -1);
  for (auto t : piece.triangles) {
    for (auto& i : t) {
      if (map[i] < 0)
        map[i] = static_cast<std::int64_t>(compact.vertices.size()),
        compact.vertices.push_back(piece.vertices[i]);
      i = static_cast<std::uint32_t>(map[i]);
    }
    compact.triangles.push_back(t);
  }
  PieceMetrics m = measure_piece_stl(compact, hemispheres().fragments[0]);
  TriMesh outer;
  add_sphere(outer, 100, false);
  EXPECT_NEAR(m.outer_area, surface_area(outer) / 2, 1e-6 * m.outer_area);
  EXPECT_NEAR(m.size_across, 200 * std::cos(kPi / 80), 1e-5);
  EXPECT_EQ(m.components, 2);  // outer and inner caps without their ring: two surfaces
}

// An arch: a thick ring around the y axis (radii 90 and 100, 40 mm wide), and
// a C-shaped fragment whose notch cuts the ring at the equator: two parts.
TEST(Metrics, NotchedFragmentCutsARingInTwo) {
  TriMesh ring;
  const int n = 180;
  auto p = [](double r, double a, double y) { return Vec3{r * std::cos(a), y, r * std::sin(a)}; };
  for (int k = 0; k < n; ++k)
    for (double r : {100.0, 90.0})
      for (double y : {-20.0, 20.0}) ring.vertices.push_back(p(r, 2 * kPi * k / n, y));
  auto id = [&](int k, int ri, int yi) {
    return static_cast<std::uint32_t>(((k % n) * 2 + ri) * 2 + yi);
  };
  auto quad = [&](std::uint32_t a, std::uint32_t b, std::uint32_t c, std::uint32_t d) {
    ring.triangles.push_back({a, b, c});
    ring.triangles.push_back({a, c, d});
  };
  for (int k = 0; k < n; ++k) {
    quad(id(k, 0, 0), id(k + 1, 0, 0), id(k + 1, 0, 1), id(k, 0, 1));  // outer
    quad(id(k, 1, 1), id(k + 1, 1, 1), id(k + 1, 1, 0), id(k, 1, 0));  // inner
    quad(id(k, 0, 1), id(k + 1, 0, 1), id(k + 1, 1, 1), id(k, 1, 1));  // y = +20
    quad(id(k, 1, 0), id(k + 1, 1, 0), id(k + 1, 0, 0), id(k, 0, 0));  // y = -20
  }
  Bvh bvh = build_bvh(ring);
  ShellGrid grid = make_shell_grid(ring, bvh, 48);
  auto dir = [](double lon, double lat) {
    lon *= kPi / 180, lat *= kPi / 180;
    return Vec3{std::cos(lat) * std::cos(lon), std::cos(lat) * std::sin(lon), std::sin(lat)};
  };
  Pattern c;
  Fragment f{{dir(-30, -60), dir(30, -60), dir(30, -10), dir(-25, -10), dir(-25, 10), dir(30, 10),
              dir(30, 60), dir(-30, 60)},
             dir(-28, 0),
             {1}};
  ASSERT_TRUE(is_counter_clockwise(f.outline));
  c.fragments = {f, Fragment{reversed(f.outline), dir(180, 0), {0}}};
  std::vector<int> labels(grid.dir.size());
  for (std::size_t i = 0; i < labels.size(); ++i)
    labels[i] = polygon_contains(f.outline, grid.dir[i]) ? 0 : 1;
  MetricOptions opt;
  PuzzleMetrics m = grid_metrics(c, labels, Mat3{}, grid, opt);
  judge(m, opt);
  EXPECT_EQ(m.pieces[0].components, 2);
  // The other piece holds the rest of the ring and, apart, the bit in the notch.
  EXPECT_EQ(m.pieces[1].components, 2);
  ASSERT_FALSE(m.pass);
  EXPECT_NE(std::find(m.reasons.begin(), m.reasons.end(), "piece_01: 2 separate parts"),
            m.reasons.end());
  // When render hands loose parts to their neighbours (pattern.adopt), only the largest
  // part of each piece counts: the parts are no rejection.
  opt.adopt_loose = true;
  PuzzleMetrics adopted = grid_metrics(c, labels, Mat3{}, grid, opt);
  judge(adopted, opt);
  EXPECT_EQ(adopted.pieces[0].components, 1);
  EXPECT_EQ(adopted.pieces[1].components, 1);
  EXPECT_EQ(std::count_if(adopted.reasons.begin(), adopted.reasons.end(),
                          [](const std::string& r) { return r.find("part") != std::string::npos; }),
            0);
}

// The cow's tail: a slab (x 80 to 90) and, 3 mm behind it, a tail (x 93 to 100) joined to
// it by a bridge above the equator only. The southern piece holds the slab's lower half and
// the tail's, apart: two parts, though on a grid coarser than the gap their rays' intervals
// lie within a cell of each other. The exact measure must say so, as the rendered STL does.
TEST(Metrics, ExactCheckSeesATailApartFromItsBody) {
  TriMesh solid = test::tail_behind_slab();
  ASSERT_EQ(split_components(solid).size(), 1u);
  ASSERT_GT(signed_volume(solid), 0);
  Bvh bvh = build_bvh(solid);
  ShellGrid grid = make_shell_grid(solid, bvh, 24);  // cells of about 6 mm at 95 mm
  MetricOptions opt;
  opt.require_magnets = false;
  opt.min_size_across = 1;
  PuzzleMetrics m = measure_metrics(hemispheres(), solid, bvh, grid, opt);
  ASSERT_EQ(m.pieces.size(), 2u);
  EXPECT_EQ(m.pieces[0].components, 1);  // north: slab, bridge and the tail's root
  EXPECT_EQ(m.pieces[1].components, 2);  // south: slab and tail, 3 mm apart
  EXPECT_FALSE(m.pass);
  EXPECT_NE(std::find(m.reasons.begin(), m.reasons.end(), "piece_02: 2 separate parts"),
            m.reasons.end());
  // The same count straight from the cut; with pattern.adopt the tail is no rejection.
  const Pattern halves = hemispheres();
  const std::vector<Vec3>& south = halves.fragments[1].outline;
  EXPECT_EQ(exact_parts(solid, south, opt), std::optional(std::pair{2, 0}));
  opt.adopt_loose = true;
  EXPECT_EQ(exact_parts(solid, south, opt), std::optional(std::pair{1, 0}));
  // The tail's lower half touches the northern piece's main body across the equator: render
  // hands it over, and the pattern passes.
  PuzzleMetrics adopted = measure_metrics(hemispheres(), solid, bvh, grid, opt);
  EXPECT_EQ(adopted.pieces[1].components, 1);
  EXPECT_TRUE(adopted.pass) << adopted.reasons.front();
  // A piece that gives a part away is measured as the body it keeps: a tail reaching 20 mm
  // below the slab, on a solid 80 mm deep, makes the southern piece about 20 mm longer than
  // its body, which is what is printed.
  TriMesh deep = test::tail_behind_slab(40, -80);
  Bvh deep_bvh = build_bvh(deep);
  ShellGrid deep_grid = make_shell_grid(deep, deep_bvh, 24);
  MetricOptions as_cut = opt;
  as_cut.adopt_loose = false;
  as_cut.require_one_component = false;  // the figures of the whole cut
  const PieceMetrics whole = measure_metrics(halves, deep, deep_bvh, deep_grid, as_cut).pieces[1];
  const PieceMetrics body = measure_metrics(halves, deep, deep_bvh, deep_grid, opt).pieces[1];
  EXPECT_EQ(body.components, 1);
  EXPECT_LT(body.size_across, whole.size_across - 10);
  const std::vector<TriMesh> south_parts = split_components(*exact_cut(deep, south));
  ASSERT_EQ(south_parts.size(), 2u);
  const TriMesh& slab = signed_volume(south_parts[0]) > signed_volume(south_parts[1])
                            ? south_parts[0]
                            : south_parts[1];
  EXPECT_NEAR(body.size_across, measure_piece_stl(slab, halves.fragments[1]).size_across, 1e-9);
  // A ragged (non-convex) outline has no cut of its own: the grid's count stands.
  const std::vector<Vec3> notched{
      {1, 0, 0}, {0, 1, 0}, {-1, 0, 0}, {0, -1, 0}, normalized(Vec3{0.5, -0.5, 0.5})};
  EXPECT_EQ(exact_parts(solid, notched, opt), std::nullopt);
}

// `n` pieces that pass every gate: 80 mm across, one part, one magnet.
PuzzleMetrics passing_pieces(int n) {
  PuzzleMetrics m;
  m.pieces.resize(static_cast<std::size_t>(n));
  for (auto& p : m.pieces)
    p.size_across = 80, p.components = 1, p.magnets_fit = 1, p.outer_area = 1000,
    p.inscribed_radius = 30;
  return m;
}

// A piece with no room for a hole at all says why, not "0.0 mm short of the edge margin".
TEST(Metrics, NoRoomForAMagnetSaysWhy) {
  PuzzleMetrics m = passing_pieces(2);
  m.pieces[0].magnets_fit = 0;
  m.pieces[0].magnet_problem = "no room for a magnet among 12 candidates (last: the wall is thin)";
  m.pieces[1].magnets_fit = 0;
  judge(m, MetricOptions{});
  ASSERT_EQ(m.reasons.size(), 2u);
  EXPECT_EQ(m.reasons[0],
            "piece_01: room for 0 of 1 magnets (no room for a magnet among 12 candidates (last: "
            "the wall is thin))");
  EXPECT_EQ(m.reasons[1], "piece_02: room for 0 of 1 magnets");
}

TEST(Metrics, JudgeNamesEveryRejection) {
  PuzzleMetrics m = passing_pieces(4);
  m.pieces[1].size_across = 40;
  m.pieces[2].empty = true;
  m.pieces[3].magnets_fit = 0;
  m.pieces[3].magnet_margin = -1.5;
  MetricOptions opt;
  judge(m, opt);
  EXPECT_FALSE(m.pass);
  ASSERT_EQ(m.reasons.size(), 3u);
  EXPECT_EQ(m.reasons[0], "piece_02: 40.0 mm across, need 50.8");
  EXPECT_EQ(m.reasons[1], "piece_03: its sector holds no material");
  EXPECT_EQ(m.reasons[2], "piece_04: room for 0 of 1 magnets (1.5 mm short of the edge margin)");
  opt.allow_empty = true;
  opt.min_size_across = 30;
  opt.require_magnets = false;
  judge(m, opt);
  EXPECT_TRUE(m.pass);
  EXPECT_GT(m.score, 0);
  EXPECT_LE(m.score, 1);
}

// A ragged piece is judged by what a child holds: a curved strip whose hull is
// wide (its size across passes) but which holds no disc of min_size_across, or
// one much longer than round, is a sliver; a convex piece as wide is not.
TEST(Metrics, JudgeRejectsRaggedSlivers) {
  PuzzleMetrics m;
  m.pieces.resize(3);
  for (auto& p : m.pieces)
    p.size_across = 90, p.components = 1, p.magnets_fit = 1, p.outer_area = 1000,
    p.inscribed_radius = 40, p.elongation = 1.4, p.convex = false;
  m.pieces[0].inscribed_radius = 15;  // a crescent 30 mm across its band
  m.pieces[1].elongation = 2.6;       // a long strip
  MetricOptions opt;
  judge(m, opt);
  EXPECT_FALSE(m.pass);
  ASSERT_EQ(m.reasons.size(), 2u);
  EXPECT_EQ(m.reasons[0], "piece_01: a sliver, 30.0 mm across its narrowest part, need 50.8");
  EXPECT_EQ(m.reasons[1],
            "piece_02: a sliver, 2.6 times as long as a round piece of its area, at most 2");
  EXPECT_DOUBLE_EQ(m.min_width, 30);
  EXPECT_DOUBLE_EQ(m.max_elongation, 2.6);
  for (auto& p : m.pieces) p.convex = true;  // convex: the size across is the width
  judge(m, opt);
  EXPECT_TRUE(m.pass) << m.reasons.front();
}

TEST(Metrics, ElongationOfKnownFragments) {
  // A cap-like regular 64-gon: its diameter is the cap's.
  std::vector<Vec3> cap;
  for (int i = 0; i < 64; ++i) {
    double t = 2 * kPi * i / 64;
    cap.push_back(normalized(Vec3{0.3 * std::cos(t), 0.3 * std::sin(t), 1}));
  }
  EXPECT_NEAR(fragment_elongation(cap), 1.0, 0.01);
  // A thin band 10 degrees wide and 90 long along the equator (a 1 x 9 strip).
  std::vector<Vec3> band;
  const double h = std::sin(5 * kPi / 180);
  for (int i = 0; i <= 30; ++i) {
    double t = kPi / 2 * i / 30;
    band.push_back(
        Vec3{std::cos(t) * std::cos(5 * kPi / 180), std::sin(t) * std::cos(5 * kPi / 180), -h});
  }
  for (int i = 30; i >= 0; --i) {
    double t = kPi / 2 * i / 30;
    band.push_back(
        Vec3{std::cos(t) * std::cos(5 * kPi / 180), std::sin(t) * std::cos(5 * kPi / 180), h});
  }
  EXPECT_GT(fragment_elongation(band), 2.4);
  EXPECT_TRUE(is_convex_outline(cap));
}

}  // namespace
}  // namespace sherd
