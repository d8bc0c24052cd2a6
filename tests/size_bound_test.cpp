#include "sherd/search/size_bound.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "sherd/fracture/voronoi.h"
#include "sherd/mesh/raycast.h"

namespace sherd {
namespace {

// A closed surface of revolution about z through O: a capsule of radius r whose axis runs
// from z = -half to z = +half (half-balls at the ends), outward when `out`.
void add_capsule(TriMesh& m, double r, double half, bool out) {
  const int around = 48, along = 96;
  const auto base = static_cast<std::uint32_t>(m.vertices.size());
  // The profile: arc length s along the capsule's meridian, from the bottom pole to the top.
  const double cap = std::numbers::pi / 2 * r, total = 2 * cap + 2 * half;
  auto point = [&](double s, double phi) {
    double rho, z;
    if (s < cap) {
      const double a = s / r;  // from the bottom pole
      rho = r * std::sin(a), z = -half - r * std::cos(a);
    } else if (s > total - cap) {
      const double a = (total - s) / r;
      rho = r * std::sin(a), z = half + r * std::cos(a);
    } else {
      rho = r, z = -half + (s - cap);
    }
    return Vec3{rho * std::cos(phi), rho * std::sin(phi), z};
  };
  m.vertices.push_back(point(0, 0));
  for (int i = 1; i < along; ++i)
    for (int j = 0; j < around; ++j)
      m.vertices.push_back(point(total * i / along, 2 * std::numbers::pi * j / around));
  m.vertices.push_back(point(total, 0));
  const auto top = static_cast<std::uint32_t>(m.vertices.size() - 1);
  auto ring = [&](int i, int j) {
    return base + 1 + static_cast<std::uint32_t>((i - 1) * around + (j % around));
  };
  auto tri = [&](std::uint32_t a, std::uint32_t b, std::uint32_t c) {
    m.triangles.push_back(out ? std::array<std::uint32_t, 3>{a, b, c}
                              : std::array<std::uint32_t, 3>{a, c, b});
  };
  for (int j = 0; j < around; ++j) tri(base, ring(1, j + 1), ring(1, j));
  for (int i = 1; i + 1 < along; ++i)
    for (int j = 0; j < around; ++j) {
      tri(ring(i, j), ring(i, j + 1), ring(i + 1, j + 1));
      tri(ring(i, j), ring(i + 1, j + 1), ring(i + 1, j));
    }
  for (int j = 0; j < around; ++j) tri(top, ring(along - 1, j), ring(along - 1, j + 1));
}

// A rod `across` mm wide and `tall` mm tall with a 10 mm wall, O at its middle.
TriMesh rod_shell(double across, double tall) {
  TriMesh m;
  add_capsule(m, across / 2, tall / 2 - across / 2, true);
  add_capsule(m, across / 2 - 10, tall / 2 - across / 2, false);
  return m;
}

PatternFactory voronoi(int cells) {
  return [cells](std::uint64_t seed) {
    VoronoiOptions v;
    v.cells = cells;
    return voronoi_pattern(v, seed);
  };
}

SizeBound bound_of(const TriMesh& shell) {
  Bvh bvh = build_bvh(shell);
  SearchOptions o;
  o.rotations_per_seed = 4;
  return size_bound(voronoi(3), shell, bvh, o, 3, 16);
}

// A rod 40 mm across gives no piece 50.8 mm across even at the fewest pieces: too small, and
// no candidate passes. Twice as large every way (80 mm across; the wall stays 10 mm), the same
// candidates' widest narrowest piece is twice as wide, so the rod is no longer too small.
TEST(SizeBound, ASlimRodIsTooSmallAndItsSizesScaleWithTheHeight) {
  const SizeBound slim = bound_of(rod_shell(40, 300));
  EXPECT_EQ(slim.pieces, 3);
  EXPECT_EQ(slim.sampled, 16);
  EXPECT_TRUE(slim.too_small);
  EXPECT_EQ(slim.passing, 0);
  EXPECT_GT(slim.widest, 20);
  EXPECT_LE(slim.widest, 40 + 1);  // never wider than the rod
  const SizeBound twice = bound_of(rod_shell(80, 600));
  EXPECT_FALSE(twice.too_small);
  EXPECT_NEAR(twice.widest / slim.widest, 2, 0.1);
  // The height the slim rod's sample names gives its pieces the margin at that height.
  const double named = height_that_fits(300, slim.widest, 50.8, kHeightMargin);
  EXPECT_GE(slim.widest * named / 300, kHeightMargin * 50.8);
  EXPECT_LT(slim.widest * (named - 10) / 300, kHeightMargin * 50.8);
}

// The named height is the smallest multiple of 10 mm at which the scaled size has the margin,
// whatever the height asked; and the size rule the shape meets as it is, with the same margin.
TEST(SizeBound, TheNamedHeightIsTheSmallestThatFits) {
  for (double height : {150.0, 300.0, 420.0})
    for (double widest : {12.5, 31.0, 43.0, 50.7}) {
      const double h = height_that_fits(height, widest, 50.8, 1.3);
      EXPECT_EQ(std::fmod(h, 10), 0);
      EXPECT_GE(widest * h / height, 1.3 * 50.8 - 1e-9) << height << " " << widest;
      EXPECT_LT(widest * (h - 10) / height, 1.3 * 50.8) << height << " " << widest;
    }
  EXPECT_EQ(height_that_fits(300, 0, 50.8, 1.3), 0);
  EXPECT_EQ(size_rule_that_fits(39, 1.3), 30);
  EXPECT_EQ(size_rule_that_fits(0, 1.3), 0);
}

// A capsule's core is a capsule (its offset by the shell and clearance), so a rod scaled to the
// named height has a core at least as wide as asked, and 10 mm lower it would not: the core
// grows faster than the height (the inset stays).
TEST(SizeBound, TheHeightForACoreGivesARodsCoreTheWidthAsked) {
  const double inset = 10.5, need = core_width_for_magnets(6, 4);
  EXPECT_EQ(need, 45);
  for (double across : {40.0, 52.0, 60.0}) {
    const double core = across - 2 * inset;  // at 300 mm
    const double h = height_for_core(300, core, need, inset);
    EXPECT_EQ(std::fmod(h, 10), 0);
    auto core_at = [&](double height) { return across * height / 300 - 2 * inset; };
    EXPECT_GE(core_at(h), need - 1e-9) << across;
    EXPECT_LT(core_at(h - 10), need) << across;
    EXPECT_LT(h, 300 * need / core - 10) << across;  // faster than in proportion
  }
  EXPECT_EQ(height_for_core(300, 50, need, inset), 300);  // wide enough already
  EXPECT_EQ(height_for_core(300, 0, need, inset), 0);     // no core
  EXPECT_GT(core_width_for_magnets(10, 4), need);         // a larger magnet needs more
}

// The build grows a fixed height never, an "auto" one up to its cap (or to the cap when the
// remedy is at most the margin above it), and moves O alone first when that gives room.
TEST(SizeBound, TheNextShapeGrowsOnlyWhatTheConfigLeavesToTheBuild) {
  const Shape at300{300, false};
  const Remedy taller{460, true, false};
  EXPECT_FALSE(next_shape(at300, taller, false, 600, true));  // a fixed height stays
  const auto grown = next_shape(at300, taller, true, 600, true);
  ASSERT_TRUE(grown);
  EXPECT_EQ(grown->height, 460);
  EXPECT_TRUE(grown->interior);
  const auto kept = next_shape(at300, taller, true, 600, false);  // mesh.centre [x, y, z]
  ASSERT_TRUE(kept);
  EXPECT_FALSE(kept->interior);
  // Above the cap: the cap when within the margin, else the verdict stands.
  const auto capped = next_shape(at300, Remedy{650, false, false}, true, 600, true);
  ASSERT_TRUE(capped);
  EXPECT_EQ(capped->height, 600);
  EXPECT_FALSE(next_shape(at300, Remedy{700, false, false}, true, 600, true));
  EXPECT_FALSE(next_shape(Shape{600, false}, Remedy{700, false, false}, true, 600, true));
  EXPECT_FALSE(next_shape(Shape{460, true}, Remedy{460, true, false}, true, 600, true));
  EXPECT_FALSE(next_shape(at300, Remedy{}, true, 600, true));  // no remedy
  // O at the interior point alone, at any height the config fixes, before growing.
  const Remedy deeper{520, false, true};
  for (bool height_auto : {false, true}) {
    const auto moved = next_shape(at300, deeper, height_auto, 600, true);
    ASSERT_TRUE(moved);
    EXPECT_EQ(moved->height, 300);
    EXPECT_TRUE(moved->interior);
  }
  EXPECT_FALSE(next_shape(at300, deeper, false, 600, false));  // O was given
  const auto then = next_shape(Shape{300, true}, deeper, true, 600, true);
  ASSERT_TRUE(then);
  EXPECT_EQ(then->height, 520);
  EXPECT_TRUE(then->interior);
}

}  // namespace
// Pieces too large for print.bed at the height "auto" starts at: a lower height, "auto" only.
TEST(SizeBound, TheNextShapeIsLowerForTheBedOnlyWhenTheHeightIsTheBuilds) {
  const Shape at300{300, true};
  Remedy lower{280, false, false, true};
  const auto lowered = next_shape(at300, lower, true, 600, true);
  ASSERT_TRUE(lowered);
  EXPECT_EQ(lowered->height, 280);
  EXPECT_TRUE(lowered->interior);                            // O stays where it was
  EXPECT_FALSE(next_shape(at300, lower, false, 600, true));  // a fixed height stays
  lower.height = 300;
  EXPECT_FALSE(next_shape(at300, lower, true, 600, true));  // not lower
  lower.height = 0;
  EXPECT_FALSE(next_shape(at300, lower, true, 600, true));  // no height known
}

}  // namespace sherd
