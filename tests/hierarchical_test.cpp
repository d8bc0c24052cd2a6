#include "sherd/fracture/hierarchical.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <map>
#include <numbers>
#include <string>
#include <tuple>

#include "sherd/base/errors.h"
#include "sherd/base/rng.h"
#include "sherd/fracture/sphere.h"
#include "sherd/fracture/spherical_polygon.h"

namespace sherd {
namespace {

constexpr double kFourPi = 4 * std::numbers::pi;

HierarchicalOptions preset(double R, double A, double rho, double sigma, int pieces) {
  HierarchicalOptions opt;
  opt.pieces = pieces;
  opt.curve.jitter = R;
  opt.curve.amplitude = A;
  opt.curve.decay = rho;
  opt.curve.smoothing = sigma;
  return opt;
}

using VertexKey = std::tuple<double, double, double>;
VertexKey key(const Vec3& v) { return {v.x, v.y, v.z}; }

// Checks every invariant of one pattern; returns the number of failures seen.
void check_pattern(const Pattern& p, const std::vector<SplitRecord>& splits,
                   const HierarchicalOptions& opt, std::uint64_t seed, int samples) {
  SCOPED_TRACE("seed " + std::to_string(seed));
  ASSERT_EQ(static_cast<int>(p.fragments.size()), opt.pieces);
  ASSERT_EQ(static_cast<int>(splits.size()), opt.pieces - 2);
  for (const SplitRecord& s : splits) {
    EXPECT_LT(std::max(s.area_inside / s.area_outside, s.area_outside / s.area_inside), opt.r);
    EXPECT_NEAR(s.area_inside + s.area_outside, s.area, 1e-9);
  }
  double total = 0;
  std::map<std::pair<VertexKey, VertexKey>, int> edges;
  std::vector<PolygonLocator> locators;
  locators.reserve(p.fragments.size());
  for (std::size_t f = 0; f < p.fragments.size(); ++f) {
    const auto& o = p.fragments[f].outline;
    EXPECT_TRUE(is_simple(o)) << "fragment " << f;
    const double a = spherical_polygon_area(o);
    EXPECT_GT(a, 1e-4) << "fragment " << f;
    total += a;
    if (opt.pieces >= 8) {
      EXPECT_TRUE(hemisphere_centre(o).has_value()) << "fragment " << f;
    }
    locators.emplace_back(o);
    EXPECT_TRUE(locators.back().contains(p.fragments[f].site)) << "fragment " << f;
    for (std::size_t i = 0; i < o.size(); ++i) {
      EXPECT_EQ(edges.count({key(o[i]), key(o[(i + 1) % o.size()])}), 0u);
      edges[{key(o[i]), key(o[(i + 1) % o.size()])}] = static_cast<int>(f);
    }
  }
  EXPECT_NEAR(total, kFourPi, 1e-6);
  // Conforming: every edge is shared, reversed, by a neighbour listed both ways.
  for (const auto& [e, f] : edges) {
    const auto it = edges.find({e.second, e.first});
    ASSERT_NE(it, edges.end());
    EXPECT_NE(it->second, f);
    const auto& nb = p.fragments[f].neighbours;
    EXPECT_NE(std::find(nb.begin(), nb.end(), it->second), nb.end());
  }
  // No gaps or overlaps: random points fall in exactly one fragment.
  Rng rng(seed ^ 0xABCDEFull);
  for (int s = 0; s < samples; ++s) {
    const Vec3 x = rng.unit_vector();
    int hits = 0;
    for (const auto& l : locators) hits += l.contains(x) ? 1 : 0;
    EXPECT_EQ(hits, 1) << "sample " << s;
  }
}

void run_seeds(const HierarchicalOptions& opt, std::uint64_t first, std::uint64_t count,
               int samples) {
  for (std::uint64_t seed = first; seed < first + count; ++seed) {
    std::vector<SplitRecord> splits;
    const Pattern p = hierarchical_pattern(opt, seed, &splits);
    check_pattern(p, splits, opt, seed, samples);
    if (::testing::Test::HasFailure()) return;
  }
}

TEST(Hierarchical, Fig10SettingsOverManySeeds) {
  run_seeds(preset(0.3, 0.1, 0.5, 0, 16), 1, 500, 40);
}
TEST(Hierarchical, StraightEdgesOverManySeeds) {
  run_seeds(preset(0.3, 0.03, 0.6, 0, 16), 1000, 200, 40);
}
TEST(Hierarchical, RaggedEdgesOverManySeeds) {
  run_seeds(preset(0.1, 0.3, 0.7, 0.5, 16), 2000, 200, 40);
}
TEST(Hierarchical, FewPiecesOverManySeeds) {
  run_seeds(preset(0.3, 0.1, 0.5, 0, 2), 3000, 50, 100);
  run_seeds(preset(0.3, 0.1, 0.5, 0, 3), 3100, 50, 100);
  run_seeds(preset(0.3, 0.1, 0.5, 0, 5), 3200, 50, 100);
  run_seeds(preset(0.3, 0.1, 0.5, 0, 8), 3300, 50, 100);
}
TEST(Hierarchical, HundredPieces) { run_seeds(preset(0.3, 0.1, 0.5, 0, 100), 4000, 10, 200); }

TEST(Hierarchical, SameSeedSamePatternOtherSeedOtherPattern) {
  const auto opt = preset(0.3, 0.1, 0.5, 0, 16);
  const Pattern a = hierarchical_pattern(opt, 7), b = hierarchical_pattern(opt, 7),
                c = hierarchical_pattern(opt, 8);
  ASSERT_EQ(a.fragments.size(), b.fragments.size());
  for (std::size_t f = 0; f < a.fragments.size(); ++f) {
    EXPECT_EQ(a.fragments[f].outline, b.fragments[f].outline);
    EXPECT_EQ(a.fragments[f].site, b.fragments[f].site);
  }
  EXPECT_NE(a.fragments[0].outline, c.fragments[0].outline);
  EXPECT_EQ(a.kind, "hierarchical");
  EXPECT_EQ(a.seed, 7u);
  EXPECT_EQ(a.parameters["hierarchical"]["m"], 6);
  EXPECT_EQ(a.parameters["hierarchical"]["r"], 4.0);
}

TEST(Hierarchical, RotationIsAppliedAndRecorded) {
  auto opt = preset(0.3, 0.1, 0.5, 0, 8);
  const Pattern plain = hierarchical_pattern(opt, 3);
  opt.rotation_degrees = {0, 0, 90};
  const Pattern turned = hierarchical_pattern(opt, 3);
  const Vec3 v = plain.fragments[0].outline[0], w = turned.fragments[0].outline[0];
  EXPECT_NEAR(w.x, -v.y, 1e-12);
  EXPECT_NEAR(w.y, v.x, 1e-12);
  EXPECT_NEAR(turned.rotation.m[0][1], -1, 1e-12);
}

TEST(Hierarchical, OutOfRangeParametersNameTheField) {
  HierarchicalOptions opt;
  opt.curve.m = 2;
  try {
    hierarchical_pattern(opt, 1);
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("pattern.hierarchical.m = 2 is out of range: use 3 to 64"),
              std::string::npos)
        << e.what();
  }
  opt = {};
  opt.curve.decay = 0;
  EXPECT_THROW(hierarchical_pattern(opt, 1), ConfigError);
  opt = {};
  opt.curve.smoothing = 1.5;
  EXPECT_THROW(hierarchical_pattern(opt, 1), ConfigError);
  opt = {};
  opt.r = 1;
  EXPECT_THROW(hierarchical_pattern(opt, 1), ConfigError);
  opt = {};
  opt.pieces = 1;
  EXPECT_THROW(hierarchical_pattern(opt, 1), ConfigError);
}

// Diameter (largest arc between any two vertices) over that of a cap of the
// same area, over all vertex pairs: the issue's definition of a sliver (> 2).
double elongation_all_pairs(const std::vector<Vec3>& outline) {
  double least = 1;
  for (std::size_t i = 0; i < outline.size(); ++i)
    for (std::size_t j = i + 1; j < outline.size(); ++j)
      least = std::min(least, dot(outline[i], outline[j]));
  const double area = spherical_polygon_area(outline);
  return std::acos(least) / (2 * std::acos(1 - area / (2 * std::numbers::pi)));
}

// The paper's Algorithm 1 with the Fig. 10 preset cuts about one fragment in
// five as a sliver; the split's shape test leaves none, within the sampling of
// the test (128 vertices).
TEST(Hierarchical, Fig10PresetCutsNoSlivers) {
  HierarchicalOptions opt = preset(0.3, 0.1, 0.5, 0, 16);
  int slivers = 0, paper_slivers = 0, fragments = 0;
  for (std::uint64_t seed = 1; seed <= 30; ++seed) {
    for (const auto& f : hierarchical_pattern(opt, seed).fragments) {
      ++fragments;
      const double e = elongation_all_pairs(f.outline);
      slivers += e > 2;
      EXPECT_LE(e, 2.05) << "seed " << seed;
    }
    HierarchicalOptions paper = opt;
    paper.max_elongation = 0;
    for (const auto& f : hierarchical_pattern(paper, seed).fragments)
      paper_slivers += elongation_all_pairs(f.outline) > 2;
  }
  EXPECT_LE(slivers, fragments / 100);
  EXPECT_GE(paper_slivers, fragments / 10);  // the test can tell
}

TEST(Hierarchical, ImpossibleSplitGivesClearError) {
  HierarchicalOptions opt;
  opt.r = 1.0001;
  opt.max_attempts_per_split = 20;
  try {
    hierarchical_pattern(opt, 1);
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("no acceptable split"), std::string::npos) << what;
    EXPECT_NE(what.find("r 1.0001"), std::string::npos) << what;
  }
}

TEST(Hierarchical, OptionsFromJson) {
  const auto j = nlohmann::json::parse(
      R"({"kind": "hierarchical", "pieces": 12, "seed": 1,
          "hierarchical": {"m": 8, "n": 5, "R": 0.2, "A": 0.15, "rho": 0.6, "sigma": 0.25, "r": 3}})");
  const auto opt = hierarchical_options_from_json(j);
  EXPECT_EQ(opt.pieces, 12);
  EXPECT_EQ(opt.curve.m, 8);
  EXPECT_EQ(opt.curve.n, 5);
  EXPECT_DOUBLE_EQ(opt.curve.jitter, 0.2);
  EXPECT_DOUBLE_EQ(opt.curve.amplitude, 0.15);
  EXPECT_DOUBLE_EQ(opt.curve.decay, 0.6);
  EXPECT_DOUBLE_EQ(opt.curve.smoothing, 0.25);
  EXPECT_DOUBLE_EQ(opt.r, 3);
  EXPECT_EQ(hierarchical_options_from_json(to_json(opt)).curve.m, 8);
  EXPECT_THROW(
      hierarchical_options_from_json(nlohmann::json::parse(R"({"hierarchical": {"mm": 3}})")),
      ConfigError);
  EXPECT_THROW(
      hierarchical_options_from_json(nlohmann::json::parse(R"({"hierarchical": {"A": "x"}})")),
      ConfigError);
}

TEST(Hierarchical, PaperPresetsLoadAndGenerate) {
  for (const char* name : {"fig6b", "fig6e", "fig10"}) {
    SCOPED_TRACE(name);
    std::ifstream in(std::string(SHERD_SOURCE_DIR) + "/examples/patterns/" + name + ".json");
    ASSERT_TRUE(in.good());
    const auto j = nlohmann::json::parse(in);
    const auto& pattern = j.at("pattern");
    EXPECT_EQ(pattern.at("kind"), "hierarchical");
    const auto opt = hierarchical_options_from_json(pattern);
    EXPECT_EQ(opt.pieces, 16);
    EXPECT_DOUBLE_EQ(opt.r, 4);
    std::vector<SplitRecord> splits;
    const auto seed = pattern.at("seed").get<std::uint64_t>();
    check_pattern(hierarchical_pattern(opt, seed, &splits), splits, opt, seed, 200);
  }
}

TEST(FractalCurve, HasMTimesTwoToTheNUnitVertices) {
  FractalOptions opt;
  opt.m = 5;
  opt.n = 3;
  Rng rng(11);
  const auto c = random_fractal_polygon(opt, rng);
  ASSERT_EQ(c.size(), 40u);
  for (const Vec3& v : c) EXPECT_NEAR(norm(v), 1, 1e-12);
}

TEST(FractalCurve, ZeroAmplitudeStaysOnAGreatCircle) {
  FractalOptions opt;
  opt.amplitude = 0;
  opt.smoothing = 0.7;
  Rng rng(5);
  const auto c = random_fractal_polygon(opt, rng);
  const Vec3 n = normalized(cross(c[0], c[c.size() / 4]));
  for (const Vec3& v : c) EXPECT_NEAR(dot(n, v), 0, 1e-12);
  EXPECT_TRUE(is_simple(c));
  EXPECT_NEAR(spherical_polygon_area(c), 2 * std::numbers::pi, 1e-9);
}

TEST(FractalCurve, SmoothingReducesRaggedness) {
  FractalOptions rough;
  rough.amplitude = 0.4;
  rough.decay = 1;
  FractalOptions smooth = rough;
  smooth.smoothing = 1;
  Rng a(9), b(9);
  const auto r = random_fractal_polygon(rough, a), s = random_fractal_polygon(smooth, b);
  auto length = [](const std::vector<Vec3>& c) {
    double l = 0;
    for (std::size_t i = 0; i < c.size(); ++i) l += arc_length(c[i], c[(i + 1) % c.size()]);
    return l;
  };
  EXPECT_LT(length(s), length(r));
}

}  // namespace
}  // namespace sherd
