#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "sherd/mesh/mesh.h"
#include "sherd/mesh/raycast.h"
#include "sherd/puzzle/magnets.h"

namespace sherd {

//! The piece number cut into the inner face, in a seven-segment font made here
//! (no OpenSCAD text(): fonts differ between OpenSCAD builds).
struct EngraveOptions {
  double height = 7;       //!< digit height, mm
  double stroke = 1.0;     //!< segment width, mm
  double depth = 0.6;      //!< engraving depth below the inner face, mm
  double hole_gap = 2;     //!< least gap to a magnet hole, mm
  double edge_margin = 3;  //!< least gap to a fracture wall (plus kerf/2), mm
  double grid_step = 2;    //!< candidate spacing, mm
  //! The farthest any shell point lies from O (0: engrave_number finds it);
  //! the caller that engraves many pieces passes it once.
  double shell_reach = 0;
};

//! The engraved number of one piece: one closed box per lit segment.
struct Engraving {
  std::string text;
  Vec3 centre;                  //!< on the inner face
  double radius = 0;            //!< every engraving vertex lies within this of centre
  std::vector<TriMesh> solids;  //!< outward-oriented, counter-clockwise seen from outside
};

//! Segment rectangles of `text` (digits only) in a plane: x right, y up, centred
//! on the origin; each as [x0, y0, x1, y1]. Throws ConfigError for a non-digit.
std::vector<std::array<double, 4>> seven_segment_boxes(const std::string& text, double height,
                                                       double stroke);

//! Places the number on the inner face of the fragment: readable from O looking
//! out, upright (z up), away from holes and walls. Empty when there is no room.
std::optional<Engraving> engrave_number(int number, const std::vector<Vec3>& outline,
                                        const Bvh& shell, const std::vector<HoleCylinder>& holes,
                                        double kerf, const EngraveOptions& opt);

//! Guide lines on the core: shallow grooves along every fragment edge.
struct GuideLineOptions {
  double width = 1.0;  //!< groove width, mm
  double depth = 0.6;  //!< groove depth below the core surface, mm
  double segment = 4;  //!< longest groove box along an edge, mm on the core
};

//! One thin box per short stretch of every fragment edge (shared edges once),
//! reaching width / 2 past both ends of the stretch (neighbouring boxes overlap,
//! never touch face to face), straddling the core surface from depth below it
//! to 0.3 mm above, for
//! sherd_core's `grooves`. Stretches
//! whose ray from O misses the core are left out.
std::vector<TriMesh> guide_line_grooves(const std::vector<std::vector<Vec3>>& outlines,
                                        const Bvh& core, const GuideLineOptions& opt);

}  // namespace sherd
