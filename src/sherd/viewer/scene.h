#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "sherd/base/vec3.h"
#include "sherd/mesh/mesh.h"

namespace sherd {

//! One magnet hole of a piece, as the viewer shows it.
struct ViewerMagnet {
  Vec3 position;   //!< where the hole opens on the piece's inner face, mm, puzzle frame
  Vec3 direction;  //!< unit vector from O along the hole axis
};

//! One printed part: a piece, the core, or one of the core's sections.
struct ViewerPart {
  std::string name;    //!< piece_03, core, core_section_1
  std::string kind;    //!< "piece", "core" or "core_section"
  std::string number;  //!< "03" for a piece; empty for the core
  int index = -1;      //!< fragment index in the pattern (pieces only)
  bool base = false;   //!< a base piece: in place from the start, no magnets
  std::string colour;  //!< "#rrggbb", the piece's colour on the pattern map
  std::string stl;     //!< the STL to print, relative to the output folder
  std::vector<ViewerMagnet> magnets;
  TriMesh mesh;                    //!< for display, puzzle frame (O at the origin, z up), mm
  std::size_t full_triangles = 0;  //!< triangles of the printed STL
};

//! What puzzle.glb and viewer.html show.
struct ViewerScene {
  std::string title;
  std::string polarity;  //!< the polarity rule, as on the assembly sheet
  bool base_fused = false;
  std::vector<ViewerPart> parts;  //!< pieces first, then the core or its sections
};

//! Simplifies every part's mesh for display (meshoptimizer): each keeps at
//! most its share of `max_triangles`, by its printed triangle count, and flat
//! regions lose the triangles that carry no shape. Returns the total kept.
std::size_t simplify_for_display(ViewerScene& scene, std::size_t max_triangles);

}  // namespace sherd
