#pragma once

#include <optional>
#include <vector>

#include "sherd/shell/shell.h"

namespace sherd {

//! The core's spindle hole, flat bottom, sections and alignment pins.
struct CoreOptions {
  double spindle_diameter = 20;         //!< through-hole along z for the rotating base; 0 = none
  std::optional<double> flat_bottom_z;  //!< cut everything below this z (a flat bottom)
  int sections = 4;         //!< printable sections K (>= 2), split by vertical planes through z
  double pin_diameter = 5;  //!< alignment-pin hole diameter, mm (pin + clearance)
  double pin_length = 16;   //!< hole length across a cut, mm (half into each section)
  int pins_per_face = 2;    //!< pins on each cut face
  double pin_skin = 1.5;    //!< least material around a pin hole, mm
};

//! A pin site on a cut face: distance from the z axis and height.
struct PinSite {
  double radius = 0;
  double z = 0;
};

//! Where the core is cut: what the core .scad files need besides the STL paths
//! and the plan's magnet holes.
struct CoreLayout {
  double size = 0;                          //!< half-size of cutting boxes; exceeds the model
  std::optional<MouthLoop> mouth;           //!< clip the core below this plane
  std::vector<std::vector<PinSite>> sites;  //!< per cut face j (angle 360 j / K)
};

//! Throws ConfigError naming the core.* key of a bad option.
void check_core_options(const CoreOptions& opt);

//! Pin sites on each cut face: the points of the core's cross-section farthest
//! apart among those with pin_length / 2 + pin_skin of material around them.
//! Throws ConfigError for bad options, GeometryError when the core is empty.
CoreLayout core_layout(const ShellSurfaces& surfaces, const CoreOptions& opt);

}  // namespace sherd
