#pragma once

#include <optional>
#include <string>
#include <vector>

#include "sherd/puzzle/magnets.h"
#include "sherd/shell/shell.h"

namespace sherd {

//! Paths as the emitted .scad files name them (relative to the scad/ folder).
struct ShellScadPaths {
  std::string library = "shell_lib.scad";         //!< copy of scad-templates/shell.scad (shell_library_scad())
  std::string outer = "../mesh/outer.stl";         //!< ShellSurfaces::outer
  std::string inner = "../mesh/inner.stl";         //!< ShellSurfaces::inner
  std::string core = "../mesh/core_surface.stl";   //!< ShellSurfaces::core
};

//! The core's spindle hole, flat bottom, sections and alignment pins.
struct CoreOptions {
  double spindle_diameter = 20;         //!< through-hole along z for the rotating base; 0 = none
  std::optional<double> flat_bottom_z;  //!< cut everything below this z (a flat bottom)
  int sections = 4;                     //!< printable sections K (>= 2), split by vertical planes through z
  double pin_diameter = 5;              //!< alignment-pin hole diameter, mm (pin + clearance)
  double pin_length = 16;               //!< hole length across a cut, mm (half into each section)
  int pins_per_face = 2;                //!< pins on each cut face
  double pin_skin = 1.5;                //!< least material around a pin hole, mm
};

//! A pin site on a cut face: distance from the z axis and height.
struct PinSite {
  double radius = 0;
  double z = 0;
};

//! Geometry the core .scad files need besides the STL paths.
struct CoreLayout {
  double size = 0;                          //!< half-size of cutting boxes; exceeds the model
  std::optional<MouthLoop> mouth;           //!< clip the core below this plane
  std::vector<std::vector<PinSite>> sites;  //!< per cut face j (angle 360 j / K)
  std::vector<HoleCylinder> magnet_holes;   //!< core_hole() of every magnet; empty = none
  int hole_sides = 32;                      //!< MagnetOptions::sides
  //! Base pieces fused to the core: the sector_mesh() of each; the core gains
  //! the artefact's solid (outer surface) within them.
  std::vector<TriMesh> fused;
  std::string grooves;                      //!< guide-line polyhedra literal; empty = none
};

//! The library text (scad-templates/shell.scad, embedded at build time).
std::string shell_library_scad();

//! scad/shell.scad: the outer solid minus the cavity (mouth left open).
std::string shell_scad(const ShellScadPaths& paths);

//! Pin sites on each cut face: the points of the core's cross-section farthest
//! apart among those with pin_length / 2 + pin_skin of material around them.
//! Throws ConfigError for bad options, GeometryError when a face has no room.
CoreLayout core_layout(const ShellSurfaces& surfaces, const CoreOptions& opt);

//! scad/core.scad: the core clipped at the mouth, minus spindle hole and bottom cut.
std::string core_scad(const ShellScadPaths& paths, const CoreLayout& layout, const CoreOptions& opt);

//! scad/core_section_<k>.scad, k in [0, K): one wedge of the core with pin
//! holes on both cut faces, laid on its first cut face (z = 0).
std::string core_section_scad(int k, const ShellScadPaths& paths, const CoreLayout& layout,
                              const CoreOptions& opt);

}  // namespace sherd
