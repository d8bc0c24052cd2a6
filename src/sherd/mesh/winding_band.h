#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include "sherd/base/vec3.h"
#include "sherd/mesh/mesh.h"

namespace sherd {

//! A point of a narrow band of grid points around a triangle soup.
struct BandPoint {
  Vec3 p;                               //!< where it is, mm
  float distance = 0;                   //!< to the nearest triangle of the soup, mm
  std::int32_t next[3] = {-1, -1, -1};  //!< the band point one spacing along +x, +y, +z (-1: none)
};

//! Which band points lie inside the soup, and what telling it cost.
struct BandInside {
  std::vector<char> inside;     //!< one per band point: winding number > 1/2
  std::size_t evaluations = 0;  //!< winding numbers evaluated
  std::size_t regions = 0;      //!< regions of band points between triangles (0: none formed)
};

//! The inside of `soup` at every point of `band` (grid points `spacing` mm
//! apart), by its generalized winding number (winding.h): the same answer as
//! evaluating it at every point, for fewer evaluations. When every edge of the
//! soup is closed as a chain (its triangles' uses of it cancel, however many:
//! overlapping, self-intersecting and non-manifold closed parts), the winding
//! number is an integer, constant between triangles: neighbouring points joined
//! by a segment that meets no triangle share it, so it is evaluated at a few
//! points of each such region, and point by point in a region whose samples
//! disagree. Loose triangles (loose_triangles: fins) add theirs at every point,
//! from a tree of their own. Any other open soup is evaluated point by point.
BandInside winding_band_inside(const TriMesh& soup, const std::vector<BandPoint>& band,
                               double spacing);

//! The triangles to set apart so that the rest of `soup` closes as a chain
//! (closed_as_chain): those hanging on an edge, like a fin a repair left, each
//! of whose edges its removal closes further; none when it closes already;
//! nullopt when that does not close it (a hole, an open surface).
std::optional<std::vector<char>> loose_triangles(const TriMesh& soup);

//! Whether every edge of `soup` is closed as a chain: vertices welded by exact
//! position, its uses in one direction as many as in the other.
bool closed_as_chain(const TriMesh& soup);

}  // namespace sherd
