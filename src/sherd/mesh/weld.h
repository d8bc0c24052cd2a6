#pragma once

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

}  // namespace sherd
