#include "sherd/search/bed_height.h"

#include <gtest/gtest.h>

#include "sherd/fracture/voronoi.h"
#include "sherd/mesh/measure.h"
#include "sherd/mesh/urn.h"

namespace sherd {
namespace {

// A pot of revolution from its outer profile (radius, height), `tall` mm tall, its box centre
// at O: the outer wall and base as a scan sees it.
TriMesh pot(std::vector<std::pair<double, double>> profile, double tall) {
  UrnProfile p;
  p.wall_thickness = 3;
  p.outer = std::move(profile);
  TriMesh m = make_urn(p, 20000, UrnSurface::Outer);
  const double scale = tall / p.height();
  const Vec3 centre = bounding_box(m).centre() * scale;
  for (Vec3& v : m.vertices) v = v * scale - centre;
  return m;
}

const CountFactory kVoronoi = [](int pieces, std::uint64_t seed) {
  VoronoiOptions v;
  v.cells = pieces;
  return voronoi_pattern(v, seed);
};

// A bowl twice as wide as tall: at 300 mm it is 640 mm wide and a piece of 16 is larger than
// the default bed; the height chosen is lower, and there the sampled pattern's pieces fit it
// and are wide enough.
TEST(BedHeight, AWideBowlIsLoweredToAHeightWhosePiecesFitTheBed) {
  const std::vector<std::pair<double, double>> bowl = {{40, 0},   {60, 6},    {90, 25},  {120, 55},
                                                       {142, 90}, {155, 125}, {160, 150}};
  const TriMesh at300 = pot(bowl, 300);
  HeightRule rule;
  const HeightForBed h = height_for_bed(surface_points(at300), 300, kVoronoi, rule);
  ASSERT_GT(h.height, 0);
  EXPECT_LT(h.height, 300);
  EXPECT_EQ(h.pieces, 16);
  EXPECT_GT(h.largest.misfit, 1) << "at 300 mm the best piece is too large";
  // At the height chosen, a sample there finds a pattern of 16 that fits and is wide enough.
  const TriMesh lower = pot(bowl, h.height);
  const BedCount there = sample_bed_fit(
      surface_points(lower), [](std::uint64_t seed) { return kVoronoi(16, seed); }, 16, rule.sample,
      rule.bed, rule.margin, rule.thickness);
  EXPECT_GT(fitting_scale(there, rule.need, 1.0, 1), 0.99);
}

// The tall Saltdean urn (300 mm tall, 280 mm wide) keeps 300 mm: its pieces fit the bed.
TEST(BedHeight, ATallUrnKeeps300Mm) {
  const TriMesh urn =
      pot({{52, 0}, {60, 16}, {96, 66}, {132, 138}, {140, 176}, {124, 228}, {96, 264}, {107, 300}},
          300);
  const HeightForBed h = height_for_bed(surface_points(urn), 300, kVoronoi, HeightRule{});
  EXPECT_EQ(h.height, 300);
}

// A rod 34 mm across and 300 mm tall: too small for 50.8 mm pieces at 300 mm even at 3 pieces;
// grown until they are (to about 580 mm), its pieces are longer than the bed: no height fits
// both.
TEST(BedHeight, ASlimRodFitsNoHeight) {
  const TriMesh rod = pot({{17, 0}, {17, 150}, {17, 300}}, 300);
  HeightRule rule;
  const HeightForBed h = height_for_bed(surface_points(rod), 300, kVoronoi, rule);
  EXPECT_EQ(h.height, 0);
  EXPECT_GT(h.grown, 300);
  // On a bed large enough for the grown pieces, the build grows it instead.
  rule.bed = Bed{800, 800, 800};
  EXPECT_EQ(height_for_bed(surface_points(rod), 300, kVoronoi, rule).height, 300);
}

// A fixed height is never lowered: its pieces fit the bed, or a verdict.
TEST(BedHeight, AFixedHeightIsKeptOrRefused) {
  const TriMesh bowl = pot({{40, 0}, {90, 25}, {142, 90}, {160, 150}}, 300);
  HeightRule rule;
  rule.height_auto = false;
  EXPECT_EQ(height_for_bed(surface_points(bowl), 300, kVoronoi, rule).height, 0);
  rule.bed = Bed{600, 600, 600};
  EXPECT_EQ(height_for_bed(surface_points(bowl), 300, kVoronoi, rule).height, 300);
}

}  // namespace
}  // namespace sherd
