#include "sherd/mesh/bed_fit.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace sherd {
namespace {

// The corners of an a × b × c box standing on its c side (upright), turned by `angle` about
// the x axis: as a scan's piece might come out of the puzzle frame.
std::vector<Vec3> box_corners(double a, double b, double c, double angle = 0) {
  std::vector<Vec3> out;
  const double co = std::cos(angle), si = std::sin(angle);
  for (int i = 0; i < 8; ++i) {
    const Vec3 p{(i & 1) * b, ((i >> 1) & 1) * c, ((i >> 2) & 1) * a};
    out.push_back({p.x, co * p.y - si * p.z, si * p.y + co * p.z});
  }
  return out;
}

TEST(BedFit, TallBarFitsLyingDown) {
  // 230 mm tall: too tall for the 210 mm height, fits the 240 mm width less the margins.
  const BedFit f = best_bed_fit(box_corners(230, 40, 30), {}, Bed{}, 5);
  EXPECT_LE(f.misfit, 1);
  EXPECT_NEAR(f.width, 230, 1e-6);
}

TEST(BedFit, BarLongerThanTheBedFitsNowhere) {
  for (double angle : {0.0, 0.4, 1.1}) {
    const BedFit f = best_bed_fit(box_corners(260, 40, 30, angle), {}, Bed{}, 5);
    // Turned, it may lie tilted on an edge (as print would lay it when nothing else fits).
    EXPECT_GT(f.misfit, 1) << angle;
    EXPECT_LE(f.misfit, 260.0 / 240 + 1e-9) << angle;
  }
  const BedFit flat = best_bed_fit(box_corners(260, 40, 30), {}, Bed{}, 5);
  EXPECT_NEAR(flat.misfit, 260.0 / 240, 1e-6);
  EXPECT_NEAR(flat.width, 260, 1e-6);
  Bed large{300, 300, 300};
  EXPECT_LE(best_bed_fit(box_corners(260, 40, 30), {}, large, 5).misfit, 1);
}

TEST(BedFit, MisfitOfTheHullIsThatOfAllPoints) {
  std::vector<Vec3> pts = box_corners(120, 60, 30, 0.3);
  for (int i = 0; i < 50; ++i) pts.push_back(pts[0] * 0.3 + pts[7] * 0.7);  // inside
  const Mat3 r = rotation_down(normalized(Vec3{1, 2, 3}));
  EXPECT_NEAR(bed_misfit(pts, r, Bed{}, 5), bed_misfit(hull_vertices(pts), r, Bed{}, 5), 1e-9);
  EXPECT_EQ(hull_vertices(pts).size(), 8u);
}

}  // namespace
}  // namespace sherd
