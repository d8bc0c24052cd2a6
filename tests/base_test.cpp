#include "sherd/puzzle/base.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "sherd/base/errors.h"
#include "sherd/fracture/voronoi.h"

namespace sherd {
namespace {

Pattern pattern_with_sites(const std::vector<double>& z) {
  Pattern p;
  for (double v : z) {
    Fragment f;
    f.site = normalized(Vec3{1, 0, v});
    f.outline = {f.site};
    p.fragments.push_back(f);
  }
  return p;
}

TEST(BasePieces, PicksTheLowestSites) {
  Pattern p = pattern_with_sites({0.5, -0.9, 0.1, -0.2, 0.8});
  BaseOptions opt;
  opt.count = 2;
  EXPECT_EQ(pick_base_pieces(p, opt), (std::vector<int>{1, 3}));
  opt.count = 0;
  EXPECT_TRUE(pick_base_pieces(p, opt).empty());
}

// base.pieces "auto": the paper's lowest 7 of 16, round(7 N / 16) of other counts.
TEST(BasePieces, AutoIsThePapersSevenOfSixteenScaled) {
  std::vector<double> z16;
  for (int i = 0; i < 16; ++i) z16.push_back(0.9 - 0.11 * ((i * 5) % 16));  // a shuffled order
  BaseOptions opt;
  opt.count = kBaseAuto;
  const std::vector<int> base = pick_base_pieces(pattern_with_sites(z16), opt);
  ASSERT_EQ(base.size(), 7u);
  double highest_base = -1, lowest_other = 1;
  for (int i = 0; i < 16; ++i)
    (is_base_piece(base, i) ? highest_base : lowest_other) =
        is_base_piece(base, i) ? std::max(highest_base, z16[static_cast<std::size_t>(i)])
                               : std::min(lowest_other, z16[static_cast<std::size_t>(i)]);
  EXPECT_LT(highest_base, lowest_other) << "the base is not the lowest 7";
  EXPECT_EQ(pick_base_pieces(pattern_with_sites(std::vector<double>(8, 0)), opt).size(), 4u);
  EXPECT_EQ(pick_base_pieces(pattern_with_sites(std::vector<double>(6, 0)), opt).size(), 3u);
  EXPECT_EQ(pick_base_pieces(pattern_with_sites(std::vector<double>(32, 0)), opt).size(), 14u);
}

TEST(BasePieces, GivenNumbersAreOneBasedAndChecked) {
  Pattern p = pattern_with_sites({0, 0, 0});
  BaseOptions opt;
  opt.numbers = {3, 1};
  EXPECT_EQ(pick_base_pieces(p, opt), (std::vector<int>{0, 2}));
  EXPECT_TRUE(is_base_piece(pick_base_pieces(p, opt), 2));
  EXPECT_FALSE(is_base_piece(pick_base_pieces(p, opt), 1));
  opt.numbers = {4};
  EXPECT_THROW(pick_base_pieces(p, opt), ConfigError);
  opt.numbers = {1, 1};
  EXPECT_THROW(pick_base_pieces(p, opt), ConfigError);
  opt.numbers.clear();
  opt.count = 4;
  EXPECT_THROW(pick_base_pieces(p, opt), ConfigError);
}

TEST(BasePieces, SevenOfSixteenVoronoiCellsAreBelowTheOthers) {
  VoronoiOptions vo;
  vo.cells = 16;
  Pattern p = voronoi_pattern(vo, 7);
  BaseOptions opt;
  opt.count = 7;
  auto base = pick_base_pieces(p, opt);
  ASSERT_EQ(base.size(), 7u);
  double highest_base = -2, lowest_other = 2;
  for (int i = 0; i < 16; ++i) {
    const double z = p.fragments[static_cast<std::size_t>(i)].site.z;
    if (is_base_piece(base, i))
      highest_base = std::max(highest_base, z);
    else
      lowest_other = std::min(lowest_other, z);
  }
  EXPECT_LE(highest_base, lowest_other);
}

}  // namespace
}  // namespace sherd
