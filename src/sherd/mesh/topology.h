#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "sherd/mesh/mesh.h"

namespace sherd {

//! Edge-based checks of a welded triangle mesh: watertightness, manifoldness,
//! orientation, connected parts and enclosed volume.
struct TopologyReport {
  std::size_t triangles = 0;
  std::size_t vertices = 0;
  std::size_t boundary_edges = 0;      //!< edges used by one triangle
  std::size_t non_manifold_edges = 0;  //!< edges used by three or more triangles
  std::size_t misoriented_edges = 0;   //!< edges two triangles traverse in the same direction
  std::size_t components = 0;          //!< parts connected through shared edges
  std::size_t flat_triangles = 0;      //!< distinct corners on one line (is_flat): zero area
  bool consistently_oriented = true;   //!< every interior edge used once in each direction
  double volume = 0;                   //!< signed, mm³; positive when oriented outward
  std::vector<std::pair<std::uint32_t, std::uint32_t>> sample_bad_edges;  //!< a few, for messages

  //! No boundary and no non-manifold edge.
  bool closed() const { return boundary_edges == 0 && non_manifold_edges == 0; }
  //! One line such as "1200 triangles, 602 vertices, 1 component, closed, oriented, volume 1.00e+06
  //! mm³", the volume in `volume_unit` (name the file's own units before the mesh is scaled).
  std::string summary(std::string_view volume_unit = "mm³") const;
};

//! Analyses edges of the mesh (vertices must already be welded).
TopologyReport analyze(const TriMesh& mesh);

//! The parts of the mesh connected through shared edges, each with its own
//! compact vertex list, in the order of their first triangle.
std::vector<TriMesh> split_components(const TriMesh& mesh);

//! Throws GeometryError naming `what` unless the mesh is closed and
//! consistently oriented.
void require_closed(const TopologyReport& report, const std::string& what);

}  // namespace sherd
