#include "sherd/pipeline/auto_height.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "sherd/mesh/measure.h"
#include "sherd/mesh/urn.h"

namespace sherd {
namespace {

// A bowl twice as wide as tall, 300 mm tall (its outer wall and base, as a scan sees it), its box
// centre at O: at 300 mm a piece of every sampled pattern is larger than the default print.bed.
TriMesh wide_bowl() {
  UrnProfile p;
  p.wall_thickness = 3;
  p.outer = {{40, 0}, {60, 6}, {90, 25}, {120, 55}, {142, 90}, {155, 125}, {160, 150}};
  TriMesh m = make_urn(p, 20000, UrnSurface::Outer);
  const double scale = 300 / p.height();
  const Vec3 centre = bounding_box(m).centre() * scale;
  for (Vec3& v : m.vertices) v = v * scale - centre;
  return m;
}

// An open flat disc of `radius` mm at height z, inside the bowl: a separate part prepare drops.
void add_disc(TriMesh& m, double radius, double z) {
  const auto centre = static_cast<std::uint32_t>(m.vertices.size());
  m.vertices.push_back({0, 0, z});
  constexpr int kSides = 48;
  for (int k = 0; k < kSides; ++k) {
    const double a = 2 * M_PI * k / kSides;
    m.vertices.push_back({radius * std::cos(a), radius * std::sin(a), z});
  }
  for (std::uint32_t k = 0; k < kSides; ++k)
    m.triangles.push_back({centre, centre + 1 + k, centre + 1 + (k + 1) % kSides});
}

// A scan in parts whose largest holds under 90 % of the surface (a wide bowl and a loose flat
// piece in it): the sample of patterns is made on the part prepare keeps, the bowl, and lowers
// the height for print.bed before the first prepare, as for the bowl alone (it used to keep
// 300 mm unsampled: the search found the pieces too large after a prepare and a search there).
TEST(AutoHeight, AScanInPartsIsSampledOnThePartPrepareKeeps) {
  const TriMesh bowl = wide_bowl();
  TriMesh parts = bowl;
  const double area = surface_area(bowl);
  add_disc(parts, std::sqrt(0.2 * area / M_PI), 0);
  ASSERT_LT(area, 0.9 * surface_area(parts));
  Config c = resolve_config(nlohmann::json{{"input", "bowl.stl"}}, "/tmp", "puzzle.json");
  c.values["mesh"]["height"] = 300;
  std::vector<std::string> lines;
  RunFlags flags;
  flags.report = [&lines](const std::string& line) { lines.push_back(line); };
  const double alone = height_for_print_bed(c, flags, bowl, true);
  ASSERT_LT(alone, 300);
  lines.clear();
  const double kept = height_for_print_bed(c, flags, parts, true);
  EXPECT_LT(kept, 300);
  EXPECT_NEAR(kept, alone, 20);
  std::string log;
  for (const std::string& line : lines) log += line + "\n";
  EXPECT_NE(log.find("sampled on the part prepare keeps"), std::string::npos) << log;
}

}  // namespace
}  // namespace sherd
