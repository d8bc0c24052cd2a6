#include "sherd/search/search.h"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <mutex>
#include <numbers>
#include <set>
#include <string>

#include "mesh_fixtures.h"
#include "sherd/fracture/hierarchical.h"
#include "sherd/fracture/sphere.h"
#include "sherd/fracture/spherical_polygon.h"
#include "sherd/fracture/voronoi.h"
#include "sherd/mesh/raycast.h"
#include "sherd/report/contact_sheet.h"

namespace sherd {
namespace {

// A closed spherical shell, radii 100 (outward) and 90 (inward), from an octahedron subdivided.
TriMesh shell() {
  TriMesh m;
  std::vector<Vec3> v{{1, 0, 0}, {0, 1, 0}, {-1, 0, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  std::vector<std::array<int, 3>> f{{0, 1, 4}, {1, 2, 4}, {2, 3, 4}, {3, 0, 4},
                                    {1, 0, 5}, {2, 1, 5}, {3, 2, 5}, {0, 3, 5}};
  const int n = 24;
  for (double r : {100.0, 90.0})
    for (const auto& t : f) {
      auto base = static_cast<std::uint32_t>(m.vertices.size());
      for (int i = 0; i <= n; ++i)
        for (int j = 0; i + j <= n; ++j) {
          Vec3 p = v[t[0]] * (double(n - i - j) / n) + v[t[1]] * (double(i) / n) +
                   v[t[2]] * (double(j) / n);
          m.vertices.push_back(normalized(p) * r);
        }
      auto id = [&](int i, int j) {
        return base + static_cast<std::uint32_t>(i * (n + 1) - i * (i - 1) / 2 + j);
      };
      auto tri = [&](std::uint32_t a, std::uint32_t b, std::uint32_t c) {
        m.triangles.push_back(r > 95 ? std::array<std::uint32_t, 3>{a, b, c}
                                     : std::array<std::uint32_t, 3>{a, c, b});
      };
      for (int i = 0; i < n; ++i)
        for (int j = 0; i + j < n; ++j) {
          tri(id(i, j), id(i + 1, j), id(i, j + 1));
          if (i + j + 1 < n) tri(id(i + 1, j), id(i + 1, j + 1), id(i, j + 1));
        }
    }
  return m;  // not welded along the octant seams: fine for rays and areas
}

PatternFactory voronoi(int cells) {
  return [cells](std::uint64_t seed) {
    VoronoiOptions v;
    v.cells = cells;
    return voronoi_pattern(v, seed);
  };
}

// "seed": "auto" with the paper's Fig. 10 preset: a pattern passes, and no
// passing candidate holds a sliver (a fragment longer than twice a round cap
// of its area, over all pairs of its vertices).
TEST(Search, HierarchicalAutoSeedPassesWithoutSlivers) {
  TriMesh s = shell();
  Bvh bvh = build_bvh(s);
  SearchOptions o;
  o.candidates = 40;
  o.rotations_per_seed = 2;
  o.metrics.grid = 32;
  o.metrics.require_magnets = false;  // the shell has no core here
  o.metrics.require_one_component =
      false;                       // on this coarse grid, crumbs would add reasons of their own
  o.metrics.min_size_across = 40;  // a sphere of 200 mm: 16 pieces of about 100 mm
  PatternFactory fig10 = [](std::uint64_t seed) {
    HierarchicalOptions h;  // m 6, n 6, R 0.3, A 0.1, rho 0.5, sigma 0, r 4: the defaults
    return hierarchical_pattern(h, seed);
  };
  SearchResult r = search_patterns(fig10, s, bvh, o);
  ASSERT_GE(r.chosen, 0);
  EXPECT_TRUE(r.chosen_exact.pass);
  int passing = 0;
  for (const auto& c : r.candidates) {
    if (!c.metrics.pass) continue;
    ++passing;
    for (const auto& f : fig10(c.seed).fragments) {
      double least = 1;
      for (std::size_t i = 0; i < f.outline.size(); ++i)
        for (std::size_t j = i + 1; j < f.outline.size(); ++j)
          least = std::min(least, dot(f.outline[i], f.outline[j]));
      const double cap =
          2 * std::acos(1 - spherical_polygon_area(f.outline) / (2 * std::numbers::pi));
      EXPECT_LE(std::acos(least) / cap, 2.05) << "seed " << c.seed;
    }
    for (const auto& p : c.metrics.pieces) {
      if (p.empty) continue;
      EXPECT_GE(p.width, o.metrics.min_size_across) << "seed " << c.seed;
    }
  }
  EXPECT_GT(passing, 0);
}

// 14 candidates, 4 rotations a seed, on a coarse grid: the searches that compare runs.
SearchOptions fourteen_candidates() {
  SearchOptions o;
  o.candidates = 14;
  o.rotations_per_seed = 4;
  o.metrics.grid = 24;
  return o;
}

TEST(Search, SameResultOnAnyThreadCount) {
  TriMesh s = shell();
  Bvh bvh = build_bvh(s);
  SearchOptions o = fourteen_candidates();
  o.threads = 1;
  SearchResult one = search_patterns(voronoi(10), s, bvh, o);
  o.threads = 3;
  SearchResult three = search_patterns(voronoi(10), s, bvh, o);
  ASSERT_EQ(one.candidates.size(), 14u);
  EXPECT_EQ(one.ranking, three.ranking);
  EXPECT_EQ(one.chosen, three.chosen);
  for (std::size_t i = 0; i < one.candidates.size(); ++i) {
    EXPECT_EQ(one.candidates[i].seed, three.candidates[i].seed);
    EXPECT_EQ(one.candidates[i].metrics.score, three.candidates[i].metrics.score);
    EXPECT_EQ(one.candidates[i].metrics.reasons, three.candidates[i].metrics.reasons);
  }
  EXPECT_EQ(one.candidates[5].seed, 2u);  // 4 rotations per seed
  EXPECT_EQ(one.candidates[5].rotation_index, 1);
}

// give_up_below: a sample whose widest narrowest piece is below the bound ends the search
// after the sample (whole seeds); a bound the sample clears changes nothing.
TEST(Search, GivesUpAfterAHopelessSample) {
  TriMesh s = shell();
  Bvh bvh = build_bvh(s);
  SearchOptions o = fourteen_candidates();
  o.verify = 0;
  SearchResult all = search_patterns(voronoi(10), s, bvh, o);
  ASSERT_EQ(all.candidates.size(), 14u);
  EXPECT_FALSE(all.gave_up);
  double widest_sampled = 0;
  for (int i = 0; i < 8; ++i)
    widest_sampled = std::max(widest_sampled, all.candidates[i].metrics.min_size_across);
  ASSERT_GT(widest_sampled, 0);
  o.sample_candidates = 6;  // two seeds of four rotations: 8 candidates
  o.give_up_below = widest_sampled * 1.01;
  SearchResult short_one = search_patterns(voronoi(10), s, bvh, o);
  EXPECT_TRUE(short_one.gave_up);
  ASSERT_EQ(short_one.candidates.size(), 8u);
  for (std::size_t i = 0; i < 8; ++i)
    EXPECT_EQ(short_one.candidates[i].metrics.score, all.candidates[i].metrics.score);
  o.give_up_below = widest_sampled * 0.99;
  SearchResult cleared = search_patterns(voronoi(10), s, bvh, o);
  EXPECT_FALSE(cleared.gave_up);
  ASSERT_EQ(cleared.candidates.size(), 14u);
  EXPECT_EQ(cleared.ranking, all.ranking);
  for (std::size_t i = 0; i < 14; ++i) {
    EXPECT_EQ(cleared.candidates[i].seed, all.candidates[i].seed);
    EXPECT_EQ(cleared.candidates[i].metrics.score, all.candidates[i].metrics.score);
  }
}

// Eight pieces for the estimate; a seed in `bad` gives 200 pieces (too small) to every later
// call, the exact check's: candidates that pass the estimate and fail the exact check.
PatternFactory failing_exact_checks(std::set<std::uint64_t> bad) {
  auto seen = std::make_shared<std::set<std::uint64_t>>();
  auto lock = std::make_shared<std::mutex>();
  return [bad, seen, lock](std::uint64_t seed) {
    bool again = false;
    {
      std::lock_guard<std::mutex> hold(*lock);
      again = !seen->insert(seed).second;
    }
    VoronoiOptions v;
    v.cells = again && bad.count(seed) ? 200 : 8;
    return voronoi_pattern(v, seed);
  };
}

// grow: a sample whose passers of the estimate were not all checked is not grown (its best
// failed the exact check, so the rest say the same); one whose passers were all checked and
// failed grows to every candidate, checks only new ones, and chooses among the rest.
TEST(Search, GrowsOnlyWhenEverySampledPasserFailedTheExactCheck) {
  TriMesh s = shell();
  Bvh bvh = build_bvh(s);
  SearchOptions o = fourteen_candidates();
  o.metrics.min_size_across = 40;
  o.metrics.require_magnets = false;  // the shell has no core here
  o.metrics.require_one_component = false;
  o.sample_candidates = 6;  // two seeds of four rotations: 8 candidates
  o.grow = true;
  o.grow_verify = 2;
  int sample_passers = 0, passers = 0;
  {
    SearchOptions plain = o;
    plain.grow = false;
    plain.verify = 0;
    SearchResult all = search_patterns(failing_exact_checks({}), s, bvh, plain);
    for (int i = 0; i < 14; ++i) {
      passers += all.candidates[i].metrics.pass;
      sample_passers += i < 8 && all.candidates[i].metrics.pass;
    }
  }
  ASSERT_GE(sample_passers, 2);
  ASSERT_GE(passers - sample_passers, 1);
  // Every exact check fails; one of the sample's passers is checked: not grown.
  o.verify = 1;
  SearchResult kept = search_patterns(failing_exact_checks({1, 2, 3, 4}), s, bvh, o);
  EXPECT_FALSE(kept.grown);
  EXPECT_EQ(kept.chosen, -1);
  EXPECT_EQ(kept.candidates.size(), 8u);
  EXPECT_EQ(kept.checked, 1);
  EXPECT_EQ(kept.sample_passed, sample_passers);
  // Every one of them is checked and fails: grown, and no candidate is checked twice.
  o.verify = sample_passers;
  SearchResult grown = search_patterns(failing_exact_checks({1, 2, 3, 4}), s, bvh, o);
  EXPECT_TRUE(grown.grown);
  EXPECT_EQ(grown.chosen, -1);
  EXPECT_EQ(grown.candidates.size(), 14u);
  EXPECT_EQ(grown.checked, sample_passers + std::min(o.grow_verify, passers - sample_passers));
  std::set<std::string> notes(grown.verify_notes.begin(), grown.verify_notes.end());
  EXPECT_EQ(notes.size(), grown.verify_notes.size());
  for (std::size_t i = 0; i < 8; ++i)
    EXPECT_EQ(grown.candidates[i].metrics.score, kept.candidates[i].metrics.score);
  // Only the sample's seeds fail the exact check: a grown candidate is chosen.
  SearchResult found = search_patterns(failing_exact_checks({1, 2}), s, bvh, o);
  EXPECT_TRUE(found.grown);
  ASSERT_GE(found.chosen, 8);
  EXPECT_TRUE(found.chosen_exact.pass);
}

// A slab with a tail behind it (mesh_fixtures.h): every seed's pattern splits it at the
// equator for the estimate, which cannot tell the tail's lower half from the slab (3 mm
// apart, cells of 6 mm): all pass it. For the exact check, seeds in `loose` split it there
// again (the tail's lower half loose), the others at y = 0 (two halves of one part each).
PatternFactory tail_cuts(std::set<std::uint64_t> loose) {
  auto seen = std::make_shared<std::set<std::uint64_t>>();
  auto lock = std::make_shared<std::mutex>();
  return [loose, seen, lock](std::uint64_t seed) {
    bool again = false;
    {
      std::lock_guard<std::mutex> hold(*lock);
      again = !seen->insert(seed).second;
    }
    const Vec3 pole = again && !loose.count(seed) ? Vec3{0, 1, 0} : Vec3{0, 0, 1};
    const auto [e1, e2] = disc_frame(pole);
    Fragment one{{e1, e2, -e1, -e2}, pole, {1}};
    Pattern p;
    p.kind = "test";
    p.fragments = {one, Fragment{reversed(one.outline), -pole, {0}}};
    return p;
  };
}

// The tail tests' search: 5 candidates, no rotation, one exact check, no size or magnet rule.
SearchOptions tail_options() {
  SearchOptions o;
  o.candidates = 5;
  o.rotate = false;
  o.verify = 1;
  o.metrics.grid = 24;
  o.metrics.min_size_across = 1;
  o.metrics.require_magnets = false;
  return o;
}

// The exact check cuts the pieces: candidates whose pieces fall in parts are rejected, and up
// to part_checks of them are checked beyond `verify` (cheaply: no magnets, no pull-off).
TEST(Search, ChecksPastPatternsWhosePiecesFallInParts) {
  TriMesh s = test::tail_behind_slab();
  Bvh bvh = build_bvh(s);
  SearchOptions o = tail_options();
  SearchResult all = search_patterns(tail_cuts({}), s, bvh, o);
  for (const auto& c : all.candidates) ASSERT_TRUE(c.metrics.pass) << c.metrics.reasons.front();
  // Seeds 1 to 3 fall in parts as cut, 4 and 5 do not: the fourth check passes.
  SearchResult r = search_patterns(tail_cuts({1, 2, 3}), s, bvh, o);
  ASSERT_GE(r.chosen, 0);
  EXPECT_EQ(r.candidates[static_cast<std::size_t>(r.chosen)].seed, 4u);
  EXPECT_EQ(r.checked, 4);
  EXPECT_EQ(r.in_parts, 3);
  EXPECT_TRUE(r.verify_notes.empty());  // counted, not a note each
  // Without those extra checks the one check `verify` allows is spent on seed 1.
  o.part_checks = 0;
  SearchResult strict = search_patterns(tail_cuts({1, 2, 3}), s, bvh, o);
  EXPECT_EQ(strict.chosen, -1);
  EXPECT_EQ(strict.checked, 1);
  EXPECT_EQ(strict.in_parts, 1);
  // A candidate that passed before (the descent's) is checked first: chosen with one check.
  o.check_first = std::pair<std::uint64_t, int>{4, 0};
  SearchResult again = search_patterns(tail_cuts({1, 2, 3}), s, bvh, o);
  ASSERT_GE(again.chosen, 0);
  EXPECT_EQ(again.candidates[static_cast<std::size_t>(again.chosen)].seed, 4u);
  EXPECT_EQ(again.checked, 1);
}

// parts_in_a_row: the exact checks stop once that many in a row found a piece in parts, and a
// grown search does not grow then (the rest of its candidates are not estimated).
TEST(Search, StopsCheckingAfterPiecesInPartsInARow) {
  TriMesh s = test::tail_behind_slab();
  Bvh bvh = build_bvh(s);
  SearchOptions o = tail_options();
  o.parts_in_a_row = 2;
  // Seeds 1 to 3 fall in parts: two checks, then none more (seed 4 would pass).
  SearchResult r = search_patterns(tail_cuts({1, 2, 3}), s, bvh, o);
  EXPECT_EQ(r.chosen, -1);
  EXPECT_EQ(r.checked, 2);
  EXPECT_EQ(r.in_parts, 2);
  EXPECT_TRUE(r.parts_stopped);
  // A check between that is not in parts starts the count again: seed 2 passes.
  SearchResult between = search_patterns(tail_cuts({1, 3}), s, bvh, o);
  ASSERT_GE(between.chosen, 0);
  EXPECT_EQ(between.candidates[static_cast<std::size_t>(between.chosen)].seed, 2u);
  EXPECT_FALSE(between.parts_stopped);
  // Grown: a sample of 2 seeds whose passers all fall in parts stops; the other seeds are not
  // estimated.
  o.grow = true;
  o.sample_candidates = 2;
  SearchResult grown = search_patterns(tail_cuts({1, 2, 3, 4, 5}), s, bvh, o);
  EXPECT_TRUE(grown.parts_stopped);
  EXPECT_FALSE(grown.grown);
  EXPECT_EQ(grown.candidates.size(), 2u);
  EXPECT_EQ(grown.checked, 2);
  // Without the budget it grows and checks every candidate.
  o.parts_in_a_row = 0;
  SearchResult all = search_patterns(tail_cuts({1, 2, 3, 4, 5}), s, bvh, o);
  EXPECT_TRUE(all.grown);
  EXPECT_EQ(all.checked, 5);
}

// known: the candidates of an earlier search are copied, not evaluated (their seeds' patterns
// are not made again), and the result is that of a search without them.
TEST(Search, ReusesKnownCandidates) {
  TriMesh s = shell();
  Bvh bvh = build_bvh(s);
  SearchOptions o = fourteen_candidates();
  o.verify = 0;
  SearchResult fresh = search_patterns(voronoi(10), s, bvh, o);
  std::vector<Candidate> first(fresh.candidates.begin(), fresh.candidates.begin() + 8);
  o.known = &first;
  auto made = std::make_shared<std::set<std::uint64_t>>();
  auto lock = std::make_shared<std::mutex>();
  PatternFactory counting = [made, lock](std::uint64_t seed) {
    {
      std::lock_guard<std::mutex> hold(*lock);
      made->insert(seed);
    }
    return voronoi(10)(seed);
  };
  SearchResult again = search_patterns(counting, s, bvh, o);
  EXPECT_EQ(*made, (std::set<std::uint64_t>{3, 4}));
  EXPECT_EQ(again.ranking, fresh.ranking);
  ASSERT_EQ(again.candidates.size(), 14u);
  for (std::size_t i = 0; i < 14; ++i) {
    EXPECT_EQ(again.candidates[i].seed, fresh.candidates[i].seed);
    EXPECT_EQ(again.candidates[i].metrics.score, fresh.candidates[i].metrics.score);
  }
  // Candidates of other seeds (another first_seed) are not taken for these.
  o.first_seed = 2;
  made->clear();
  search_patterns(counting, s, bvh, o);
  EXPECT_EQ(made->size(), 4u);
}

TEST(Search, ChoosesAPassingCandidateAndWritesEveryOne) {
  TriMesh s = shell();
  Bvh bvh = build_bvh(s);
  SearchOptions o;
  o.candidates = 6;
  o.rotations_per_seed = 2;
  o.metrics.grid = 32;
  SearchResult r = search_patterns(voronoi(8), s, bvh, o);
  ASSERT_GE(r.chosen, 0);
  EXPECT_TRUE(r.chosen_exact.pass);
  EXPECT_EQ(r.chosen_pattern.fragments.size(), 8u);
  const Candidate& c = r.candidates[r.chosen];
  // The recorded Euler angles reproduce the rotation.
  Mat3 q = rotation_from_euler_degrees(c.euler_degrees);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) EXPECT_NEAR(q.m[i][j], c.rotation.m[i][j], 1e-12);
  auto j = candidates_json(r, o);
  ASSERT_EQ(j["candidates"].size(), 6u);
  EXPECT_EQ(j["chosen"]["seed"], c.seed);
  EXPECT_EQ(j["candidates"][0]["pieces"].size(), 8u);
  std::string csv = candidates_csv(r);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 7);
}

TEST(Search, RejectionsNameTheirReasons) {
  TriMesh s = shell();
  Bvh bvh = build_bvh(s);
  SearchOptions o;
  o.candidates = 4;
  o.rotations_per_seed = 2;
  o.metrics.grid = 24;
  o.metrics.min_size_across = 400;  // more than the shell's diameter
  o.metrics.require_one_component =
      false;  // on this coarse grid, crumbs would add reasons of their own
  SearchResult r = search_patterns(voronoi(6), s, bvh, o);
  EXPECT_EQ(r.chosen, -1);
  for (const auto& c : r.candidates) {
    EXPECT_FALSE(c.metrics.pass);
    ASSERT_EQ(c.metrics.reasons.size(), 6u);
    EXPECT_NE(c.metrics.reasons[0].find("mm across, need 400"), std::string::npos)
        << c.metrics.reasons[0];
  }
  ContactSheetOptions sheet;
  sheet.top = 3;
  sheet.rejected = 2;
  std::string svg = contact_sheet(r, voronoi(6), sheet);
  std::size_t groups = 0;
  for (auto at = svg.find("class=\"candidate\""); at != std::string::npos;
       at = svg.find("class=\"candidate\"", at + 1))
    ++groups;
  EXPECT_EQ(groups, 2u);  // nothing passed: only the rejected ones
  EXPECT_NE(svg.find("rejected: piece_01:"), std::string::npos);
}

TEST(Search, FailedPatternGenerationIsARejection) {
  TriMesh s = shell();
  Bvh bvh = build_bvh(s);
  SearchOptions o;
  o.candidates = 3;
  o.rotate = false;
  o.metrics.grid = 16;
  PatternFactory f = [](std::uint64_t seed) -> Pattern {
    if (seed == 2) throw std::runtime_error("no split found");
    VoronoiOptions v;
    v.cells = 6;
    return voronoi_pattern(v, seed);
  };
  SearchResult r = search_patterns(f, s, bvh, o);
  EXPECT_EQ(r.candidates[1].error, "no split found");
  EXPECT_EQ(r.candidates[1].metrics.reasons.front(), "pattern generation failed: no split found");
  EXPECT_EQ(r.candidates[1].rank, 3);
}

}  // namespace
}  // namespace sherd
