// The star core grown along its rays (shell/radial_offset.h), by its invariants: the same
// closed, outward mesh with each vertex moved out along its ray to the asked distance from
// the core, and its triangles about that far too.
#include "sherd/shell/radial_offset.h"

#include <gtest/gtest.h>

#include <cmath>

#include "mesh_fixtures.h"
#include "sherd/mesh/measure.h"
#include "sherd/mesh/raycast.h"
#include "sherd/mesh/topology.h"
#include "sherd/shell/star_core.h"

namespace sherd {
namespace {

// A 60 x 40 x 30 mm box around O, cut to what O sees within 45 degrees (its corners lowered):
// creases and flats, like a cut core.
StarCore box_core() {
  TriMesh box = test::cube();
  for (Vec3& v : box.vertices) v = Vec3{60 * v.x - 30, 40 * v.y - 20, 30 * v.z - 15};
  std::optional<StarCore> star = star_shaped_core(box, 2, 45);
  EXPECT_TRUE(star.has_value());
  return star ? *star : StarCore{};
}

TEST(RadialOffset, EveryVertexMovesOutAlongItsRayToTheDistance) {
  const StarCore star = box_core();
  ASSERT_GT(star.core.vertices.size(), 1000u);
  const double clearance = 0.5;
  const std::optional<TriMesh> grown = radial_offset(star.core, star.core, clearance);
  ASSERT_TRUE(grown.has_value());
  ASSERT_EQ(grown->triangles, star.core.triangles);
  const TopologyReport t = analyze(*grown);
  EXPECT_TRUE(t.closed());
  EXPECT_TRUE(t.consistently_oriented);
  EXPECT_GT(t.volume, star.volume);
  const Bvh core = build_bvh(star.core);
  for (std::size_t i = 0; i < grown->vertices.size(); ++i) {
    const Vec3 from = star.core.vertices[i], to = grown->vertices[i];
    EXPECT_NEAR(distance_to_surface(core, to), clearance, 1e-3) << "vertex " << i;
    EXPECT_GT(norm(to), norm(from)) << "vertex " << i << " moved in";
    EXPECT_LT(norm(cross(normalized(to), normalized(from))), 1e-9)
        << "vertex " << i << " left its ray";
  }
}

TEST(RadialOffset, TrianglesStayAboutTheDistanceFromTheCore) {
  const StarCore star = box_core();
  const double clearance = 0.5;
  const std::optional<TriMesh> grown = radial_offset(star.core, star.core, clearance);
  ASSERT_TRUE(grown.has_value());
  const Bvh core = build_bvh(star.core), out = build_bvh(*grown);
  double least = 1e9, most = 0;
  for (const auto& f : grown->triangles) {
    const Vec3 c = (grown->vertices[f[0]] + grown->vertices[f[1]] + grown->vertices[f[2]]) / 3.0;
    const double d = distance_to_surface(core, c);
    least = std::min(least, d), most = std::max(most, d);
  }
  // Between the rays (2 mm apart) a triangle cuts across the grown surface's rounded edges
  // (the core's convex creases) and bridges its sharp ones (the concave creases).
  EXPECT_GT(least, 0.6 * clearance);
  EXPECT_LT(most, 1.3 * clearance);
  // The core lies inside it, about the clearance away all over: least at the core's creases,
  // where the triangles between two rays cut across the grown surface's rounded edge.
  double nearest = 1e9;
  for (const Vec3& v : star.core.vertices) {
    EXPECT_TRUE(is_inside(out, v));
    nearest = std::min(nearest, distance_to_surface(out, v));
  }
  EXPECT_GT(nearest, 0.5 * clearance);
}

TEST(RadialOffset, NothingWhenARayStartsAtO) {
  StarCore star = box_core();
  star.core.vertices[0] = {0, 0, 0};
  EXPECT_FALSE(radial_offset(star.core, star.core, 0.5).has_value());
}

}  // namespace
}  // namespace sherd
