#pragma once

#include <string>
#include <vector>

#include "sherd/puzzle/magnets.h"
#include "sherd/shell/core_layout.h"

namespace sherd {

//! Paths as the emitted .scad files name them (relative to the scad/ folder).
struct ShellScadPaths {
  std::string library =
      "shell_lib.scad";  //!< copy of scad-templates/shell.scad (shell_library_scad())
  std::string outer = "../mesh/outer.stl";        //!< ShellSurfaces::outer
  std::string inner = "../mesh/inner.stl";        //!< ShellSurfaces::inner
  std::string core = "../mesh/core_surface.stl";  //!< ShellSurfaces::core
};

//! What the plan cuts into (or adds to) the core besides its layout.
struct CoreCuts {
  std::vector<HoleCylinder> magnet_holes;  //!< core_hole() of every magnet; empty = none
  int hole_sides = 32;                     //!< MagnetOptions::sides
  //! Base pieces fused to the core: the sector_mesh() of each; the core gains
  //! the artefact's solid (outer surface) within them.
  std::vector<TriMesh> fused;
  std::vector<TriMesh> grooves;  //!< guide_line_grooves(); empty = none
};

//! The library text (scad-templates/shell.scad, embedded at build time).
std::string shell_library_scad();

//! scad/shell.scad: the outer solid minus the cavity (mouth left open).
std::string shell_scad(const ShellScadPaths& paths);

//! scad/core.scad: the core clipped at the mouth, minus spindle hole and bottom cut.
std::string core_scad(const ShellScadPaths& paths, const CoreLayout& layout, const CoreCuts& cuts,
                      const CoreOptions& opt);

//! scad/core_section_<n>.scad, n = tier K + k + 1 for wedge k in [0, K) and tier in
//! [0, layout.tiers): one wedge of the core (between the tier cuts layout.cuts, from
//! the bottom) with pin holes on all its cut faces, laid on its first vertical cut
//! face (z = 0).
std::string core_section_scad(int k, const ShellScadPaths& paths, const CoreLayout& layout,
                              const CoreCuts& cuts, const CoreOptions& opt, int tier = 0);

}  // namespace sherd
