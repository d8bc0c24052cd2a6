#include "sherd/puzzle/chunks.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "sherd/base/rng.h"
#include "sherd/fracture/voronoi.h"
#include "sherd/mesh/measure.h"
#include "sherd/mesh/read_mesh.h"
#include "sherd/mesh/topology.h"
#include "sherd/mesh/urn.h"
#include "temp_dir.h"

namespace sherd {
namespace {

const std::filesystem::path kSaltdean =
    std::filesystem::path(SHERD_SOURCE_DIR) / "examples/saltdean-urn/profile.json";

TriMesh box(Vec3 lo, Vec3 hi) {
  TriMesh m;
  for (int k = 0; k < 8; ++k)
    m.vertices.push_back({k & 1 ? hi.x : lo.x, k & 2 ? hi.y : lo.y, k & 4 ? hi.z : lo.z});
  const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                           {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& q : quads) {
    m.triangles.push_back({std::uint32_t(q[0]), std::uint32_t(q[1]), std::uint32_t(q[2])});
    m.triangles.push_back({std::uint32_t(q[0]), std::uint32_t(q[2]), std::uint32_t(q[3])});
  }
  return m;
}

// The urn, centred on its bounding box (a thick-walled vessel: cuts through it
// give bands and rings, caps with holes).
const TriMesh& urn() {
  static const TriMesh m = [] {
    TriMesh u = make_urn(read_urn_profile(kSaltdean), 20000);
    Box b = bounding_box(u);
    Vec3 c = b.centre();
    for (auto& v : u.vertices) v -= c;
    return u;
  }();
  return m;
}

void expect_closed(const TriMesh& m, const char* what) {
  TopologyReport r = analyze(m);
  EXPECT_TRUE(r.closed()) << what << ": " << r.summary();
  EXPECT_TRUE(r.consistently_oriented) << what << ": " << r.summary();
}

HalfSpace flipped(const HalfSpace& h) { return {-h.normal, -h.offset}; }

TEST(ClipClosed, BoxHalvesAddUpAndClose) {
  TriMesh b = box({0, 0, 0}, {2, 3, 5});
  HalfSpace h{normalized(Vec3{1, 2, 3}), 2.0};
  ClipStats st;
  TriMesh a = clip_closed(b, h, 1e-3, &st), c = clip_closed(b, flipped({h.normal, st.offset_used}));
  expect_closed(a, "kept side");
  expect_closed(c, "other side");
  EXPECT_NEAR(signed_volume(a) + signed_volume(c), 30.0, 1e-4);
  EXPECT_GT(signed_volume(a), 0);
  EXPECT_GT(signed_volume(c), 0);
}

TEST(ClipClosed, KeepsEverythingOrNothing) {
  TriMesh b = box({0, 0, 0}, {1, 1, 1});
  EXPECT_EQ(clip_closed(b, {{0, 0, 1}, -1}).triangles.size(), b.triangles.size());
  EXPECT_TRUE(clip_closed(b, {{0, 0, 1}, 2}).triangles.empty());
}

TEST(ClipClosed, PlaneThroughVerticesIsMovedOff) {
  TriMesh b = box({0, 0, 0}, {1, 1, 1});
  TriMesh a = clip_closed(b, {{0, 0, 1}, 0.5}), top = clip_closed(b, {{0, 0, 1}, 1.0});
  expect_closed(a, "half");
  EXPECT_NEAR(signed_volume(a), 0.5, 1e-6);
  // z >= 1 passes through four corners: the plane moves down off them.
  expect_closed(top, "sliver");
  EXPECT_GT(signed_volume(top), 0);
  EXPECT_LT(signed_volume(top), 1e-2);
}

TEST(ClipClosed, UrnCutsWithHolesStayClosedAndAddUp) {
  const TriMesh& u = urn();
  const double total = signed_volume(u);
  Rng rng(7);
  for (int i = 0; i < 12; ++i) {
    HalfSpace h{rng.unit_vector(), 20 * rng.signed_unit()};
    ClipStats st;
    TriMesh a = clip_closed(u, h, 1e-3, &st),
            c = clip_closed(u, flipped({h.normal, st.offset_used}));
    expect_closed(a, "kept side");
    expect_closed(c, "other side");
    EXPECT_GE(st.cap_loops, 1u);
    EXPECT_EQ(st.forced_ears, 0u);
    EXPECT_NEAR((signed_volume(a) + signed_volume(c)) / total, 1.0, 1e-6) << "cut " << i;
  }
}

// The region holds the sector (with its margin); the chunk and the pieces of
// the rest of space (one per plane) add up to the shell.
TEST(ChunkRegion, CoversSectorAndPartitionAddsUp) {
  const TriMesh& u = urn();
  const double total = signed_volume(u);
  VoronoiOptions vo;
  vo.cells = 16;
  Pattern p = voronoi_pattern(vo, 3);
  ChunkOptions opt;
  opt.clearance_mm = 0;  // no plane moves, so the parts are an exact partition
  Rng rng(11);
  for (const Fragment& f : p.fragments) {
    auto region = chunk_region(f.outline, opt);
    ASSERT_GE(region.size(), 3u);
    const auto& o = f.outline;
    for (size_t i = 0; i < o.size(); ++i) {
      // Points on the sector's walls and at its corners, far and near.
      Vec3 a = o[i], b = o[(i + 1) % o.size()];
      for (double t : {0.0, 0.3, 0.7})
        for (double r : {1.0, 80.0, 300.0})
          EXPECT_TRUE(in_region(region, r * normalized((1 - t) * a + t * b), opt.margin_mm - 1e-9));
    }
    for (int k = 0; k < 20; ++k) {  // random points in the cell: convex combinations of its corners
      Vec3 d{};
      for (const auto& v : o) d += (0.01 + rng.uniform()) * v;
      EXPECT_TRUE(in_region(region, 150 * normalized(d), opt.margin_mm - 1e-9));
    }
    TriMesh chunk = cut_chunk(u, region, opt);
    expect_closed(chunk, "chunk");
    double sum = signed_volume(chunk);
    std::vector<HalfSpace> prefix;
    for (const auto& h : region) {
      auto rest = prefix;
      rest.push_back(flipped(h));
      TriMesh piece = cut_chunk(u, rest, opt);
      expect_closed(piece, "complement part");
      sum += signed_volume(piece);
      prefix.push_back(h);
    }
    EXPECT_NEAR(sum / total, 1.0, 1e-6);
    EXPECT_LT(signed_volume(chunk), 0.5 * total);
  }
}

TEST(ChunkRegion, TooWideOutlineIsUnbounded) {
  std::vector<Vec3> hemi = {{1, 0, 0}, {0, 1, 0}, {-1, 0, 0.01}, {0, -1, 0}};
  EXPECT_TRUE(chunk_region(hemi).empty());
}

// Two boxes that share no corner in double precision but touch along an edge once the STL's
// floats round them: a chunk like that is refused (the piece then imports the whole shell).
TEST(StlDefects, SaysWhatTheFloatsWouldBreak) {
  EXPECT_EQ(stl_defects(box({0, 0, 0}, {10, 10, 10})), "");
  TriMesh two = box({0, 0, 0}, {10, 10, 10});
  const TriMesh other = box({10 + 1e-9, 10 + 1e-9, 0}, {20, 20, 10});
  const auto base = static_cast<std::uint32_t>(two.vertices.size());
  two.vertices.insert(two.vertices.end(), other.vertices.begin(), other.vertices.end());
  for (auto t : other.triangles) two.triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
  ASSERT_TRUE(analyze(two).closed());  // as doubles: two closed boxes apart
  const std::string why = stl_defects(two);
  EXPECT_NE(why.find("not a closed solid in single precision"), std::string::npos) << why;
  EXPECT_NE(why.find("1 non-manifold"), std::string::npos) << why;
}

TEST(WriteChunks, FilesReadBackClosed) {
  VoronoiOptions vo;
  vo.cells = 6;
  Pattern p = voronoi_pattern(vo, 5);
  std::vector<ChunkRequest> req;
  for (size_t i = 0; i < p.fragments.size(); ++i)
    req.push_back({"piece_" + std::to_string(i), p.fragments[i].outline});
  const test::TempDir tmp("chunks");
  const auto dir = tmp / "chunks";
  auto results = write_chunks(urn(), req, dir);
  ASSERT_EQ(results.size(), req.size());
  for (const auto& r : results) {
    if (r.file.empty()) continue;
    TriMesh m = read_mesh(r.file);
    expect_closed(m, r.name.c_str());
    EXPECT_LE(m.triangles.size(), r.triangles);  // the reader drops zero-area cap triangles
    EXPECT_GT(m.triangles.size(), r.triangles * 9 / 10);
  }
}

}  // namespace
}  // namespace sherd
