#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "sherd/mesh/mesh.h"

namespace sherd {

//! What weld() changed, for log lines and messages.
struct WeldStats {
  std::size_t vertices_in = 0;
  std::size_t vertices_out = 0;
  std::size_t degenerate_dropped = 0;  //!< triangles that used one vertex twice after welding
};

//! Incremental exact-position welding (open addressing), for readers that
//! decode a triangle soup and should not build it first.
class Welder {
 public:
  //! `expected` = number of positions that will be added (sizes the table).
  explicit Welder(std::size_t expected);
  //! The id of p, a new one if no earlier position was bitwise equal (-0 == +0).
  std::uint32_t add(const Vec3& p);
  //! The distinct positions, in order of first appearance.
  std::vector<Vec3>& vertices() { return vertices_; }

 private:
  std::vector<std::uint32_t> slots_;
  std::size_t mask_ = 0;
  std::vector<Vec3> vertices_;
};

//! Merges vertices at exactly the same position (bitwise, with -0 == +0),
//! drops triangles that repeat a vertex and vertices no triangle uses.
//! Triangle order and orientation are kept.
TriMesh weld(const TriMesh& mesh, WeldStats* stats = nullptr);

//! Whether the triangle's three distinct corners lie exactly on one line (zero area, its
//! cross product (b - a) x (c - a) exactly 0, as mesh checkers compute it): a triangle that
//! slicers and checkers count as degenerate, its edges as non-manifold.
bool is_flat(const TriMesh& mesh, const std::array<std::uint32_t, 3>& t);

//! Mends flat triangles (is_flat): each goes, and the triangle across its longest edge is
//! split at the flat one's middle corner into two (the first in its place, the second
//! appended), so the surface stays closed and covers the same points. Engines' booleans leave
//! them where a cut grazes a vertex (three corners a float step apart). A half that is an
//! existing triangle the other way round goes with that triangle. A flat triangle whose
//! longest edge is not shared by exactly one other triangle, the other way round, is kept.
//! Returns how many were mended; vertices are not changed.
std::size_t mend_flat_triangles(TriMesh& mesh);

}  // namespace sherd
