#include "sherd/shell/repair.h"

#include <gtest/gtest.h>

#include <numbers>

#include "shell_fixtures.h"
#include "sherd/base/errors.h"
#include "sherd/base/rng.h"
#include "sherd/mesh/measure.h"
#include "sherd/mesh/topology.h"
#include "sherd/mesh/urn.h"
#include "sherd/shell/shell.h"

namespace sherd {
namespace {

using testing::uv_sphere;

TriMesh merged(const TriMesh& a, const TriMesh& b) {
  TriMesh m = a;
  auto base = static_cast<std::uint32_t>(m.vertices.size());
  m.vertices.insert(m.vertices.end(), b.vertices.begin(), b.vertices.end());
  for (auto t : b.triangles) m.triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
  return m;
}

void expect_clean_solid(const TriMesh& m) {
  TopologyReport r = analyze(m);
  EXPECT_TRUE(r.closed()) << r.summary();
  EXPECT_TRUE(r.consistently_oriented) << r.summary();
  EXPECT_GT(r.volume, 0);
}

TEST(Repair, CleanScanPassesUnchanged) {
  TriMesh s = uv_sphere(20, 16, 32);
  ScanReport r;
  TriMesh out = repair_scan(s, {}, &r);
  EXPECT_EQ(out.triangles.size(), s.triangles.size());
  EXPECT_EQ(
      r.duplicate_triangles + r.degenerate_triangles + r.non_manifold_edges + r.flipped_triangles,
      0u);
  EXPECT_EQ(r.components_found, 1u);
  EXPECT_EQ(r.boundary_loops, 0u);
  EXPECT_EQ(r.self_intersections, 0u);
  EXPECT_TRUE(r.notes.empty());
  EXPECT_NEAR(signed_volume(out), signed_volume(s), 1e-9);
}

TEST(Repair, DuplicateAndDegenerateTrianglesAreDropped) {
  TriMesh s = uv_sphere(20, 16, 32);
  std::size_t n = s.triangles.size();
  for (int i = 0; i < 5; ++i) s.triangles.push_back(s.triangles[7 * i]);
  auto t = s.triangles[3];
  s.triangles.push_back({t[2], t[0], t[1]});  // the same triangle, rotated
  s.vertices.push_back(s.vertices[5]);        // a duplicate vertex, welded away
  s.triangles.push_back({5, 5, 6});
  s.triangles.push_back({5, static_cast<std::uint32_t>(s.vertices.size() - 1), 9});
  ScanReport r;
  TriMesh out = repair_scan(s, {}, &r);
  EXPECT_EQ(r.duplicate_triangles, 6u);
  EXPECT_EQ(r.degenerate_triangles, 2u);
  EXPECT_EQ(r.vertices_merged, 1u);
  EXPECT_EQ(out.triangles.size(), n);
  expect_clean_solid(out);
}

TEST(Repair, NonManifoldEdgesAreCutBack) {
  TriMesh s = uv_sphere(20, 16, 32);
  auto t = s.triangles[40];
  s.vertices.push_back({0, 0, 100});
  s.triangles.push_back({t[0], t[1], static_cast<std::uint32_t>(s.vertices.size() - 1)});
  EXPECT_EQ(analyze(s).non_manifold_edges, 1u);
  ScanReport r;
  TriMesh out = repair_scan(s, {}, &r);
  EXPECT_EQ(r.non_manifold_edges, 1u);
  EXPECT_EQ(r.non_manifold_dropped, 1u);
  expect_clean_solid(out);
}

TEST(Repair, InconsistentAndInvertedOrientationIsFixed) {
  TriMesh s = uv_sphere(20, 16, 32);
  Rng rng(4);
  std::size_t flipped = 0;
  for (auto& t : s.triangles)
    if (rng.uniform() < 0.2) std::swap(t[1], t[2]), ++flipped;
  ASSERT_GT(flipped, 10u);
  ScanReport r;
  TriMesh out = repair_scan(s, {}, &r);
  EXPECT_EQ(r.flipped_triangles, flipped);
  expect_clean_solid(out);

  TriMesh inverted = uv_sphere(20, 16, 32);
  for (auto& t : inverted.triangles) std::swap(t[1], t[2]);
  out = repair_scan(inverted, {}, &r);
  EXPECT_EQ(r.flipped_triangles, inverted.triangles.size());
  expect_clean_solid(out);
}

TEST(Repair, SeveralComponentsKeepTheLargestOrAll) {
  // The small one is 4 % of the area: a speck, not a part of the artefact.
  TriMesh s = merged(uv_sphere(4, 12, 24, {100, 0, 0}), uv_sphere(20, 16, 32));
  ScanReport r;
  TriMesh out = repair_scan(s, {}, &r);
  EXPECT_EQ(r.components_found, 2u);
  EXPECT_EQ(r.components_kept, 1u);
  EXPECT_NEAR(signed_volume(out), signed_volume(uv_sphere(20, 16, 32)), 1e-6);
  ASSERT_FALSE(r.notes.empty());
  EXPECT_NE(r.notes.front().find("kept the largest of 2 parts"), std::string::npos)
      << r.notes.front();
  RepairOptions all;
  all.keep_all_components = true;
  out = repair_scan(s, all, &r);
  EXPECT_EQ(r.components_kept, 2u);
  EXPECT_EQ(analyze(out).components, 2u);
}

TEST(Repair, ClosedPartsOfSomeSizeAreKeptToBeJoined) {
  // A body and a limb modelled through it: two closed parts, the limb 36 % of the area.
  const TriMesh s = merged(uv_sphere(20, 16, 32), uv_sphere(15, 16, 32, {25, 0, 0}));
  ScanReport r;
  TriMesh out = repair_scan(s, {}, &r);
  EXPECT_TRUE(r.join_parts);
  EXPECT_EQ(r.components_kept, 2u);
  EXPECT_EQ(analyze(out).components, 2u);
  ASSERT_FALSE(r.notes.empty());
  EXPECT_NE(r.notes.front().find("one solid by their winding number"), std::string::npos)
      << r.notes.front();
  // Asked for the largest alone, or with a part that is an open surface, the largest is kept.
  RepairOptions largest;
  largest.min_largest_share = 0;
  EXPECT_EQ(analyze(repair_scan(s, largest, &r)).components, 1u);
  EXPECT_FALSE(r.join_parts);
  TriMesh patch = uv_sphere(15, 16, 32, {25, 0, 0});
  patch.triangles.resize(patch.triangles.size() / 2);  // a cap: open
  EXPECT_EQ(analyze(repair_scan(merged(uv_sphere(20, 16, 32), patch), {}, &r)).components, 1u);
  EXPECT_FALSE(r.join_parts);
}

TEST(Repair, SmallHolesAreFilledAndTheMouthStaysOpen) {
  UrnProfile profile = read_urn_profile(SHERD_SOURCE_DIR "/examples/saltdean-urn/profile.json");
  TriMesh scan = testing::urn_outer_surface(profile, 64, 2);
  for (std::size_t i : {880u, 500u, 200u})
    scan.triangles.erase(scan.triangles.begin() + static_cast<long>(i));
  ASSERT_EQ(boundary_loops(scan).size(), 4u);
  ScanReport r;
  TriMesh out = repair_scan(scan, {}, &r);
  EXPECT_EQ(r.holes_filled, 3u);
  EXPECT_EQ(r.loops_left_open, 1u);
  auto loops = boundary_loops(out);
  ASSERT_EQ(loops.size(), 1u);
  EXPECT_EQ(loops[0].size(), 64u);
  ShellOptions opt;
  opt.voxel = 4;
  EXPECT_TRUE(make_shell_surfaces(out, opt).mouth);

  RepairOptions closed;
  closed.fill_all_holes = true;
  out = repair_scan(scan, closed, &r);
  EXPECT_EQ(r.holes_filled, 4u);
  expect_clean_solid(out);
}

TEST(Repair, SelfIntersectionsAreReported) {
  ScanReport r;
  RepairOptions all;
  all.keep_all_components = true;
  repair_scan(merged(uv_sphere(20, 16, 32), uv_sphere(20, 16, 32, {15, 0, 0})), all, &r);
  EXPECT_GT(r.self_intersections, 10u);
  EXPECT_GT(r.triangles_tested, 0u);
  EXPECT_EQ(count_self_intersections(uv_sphere(20, 16, 32), 0), 0u);
}

TEST(Repair, NothingUsableIsAGeometryError) {
  TriMesh s;
  s.vertices = {{0, 0, 0}, {1, 0, 0}};
  s.triangles = {{0, 0, 1}, {1, 1, 0}};
  EXPECT_THROW(repair_scan(s, {}, nullptr), GeometryError);
}

}  // namespace
}  // namespace sherd
