#pragma once

#include <array>
#include <optional>
#include <string>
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
  //! Horizontal tiers of every section (cuts across z, pinned like the vertical cuts);
  //! 0 = auto: the fewest (at most kMaxCoreTiers) whose sections all fit `bed`.
  int tiers = 1;
  std::array<double, 3> bed{250, 210, 210};  //!< printer build volume x, y, z, mm (print.bed)
  double bed_margin = 5;                     //!< gap from the bed's edge, mm (print.margin)
};

//! The most tiers core.tiers "auto" tries before giving up on a bed.
inline constexpr int kMaxCoreTiers = 8;
//! How far a tier cut may move from its equal-tier height to keep clear of magnet holes
//! and pins, in tier heights.
inline constexpr double kTierCutShift = 0.125;

//! A pin site on a cut face: distance from the z axis and height.
struct PinSite {
  double radius = 0;
  double z = 0;
};

//! A horizontal cut between two tiers of the core's sections.
struct TierCut {
  double z = 0;  //!< height of the cut plane, mm
  //! Vertical alignment-pin holes across the cut, [x, y] per wedge k (angles 360 k / K to
  //! 360 (k + 1) / K); a wedge without room for one aligns on its vertical faces only.
  std::vector<std::vector<std::array<double, 2>>> sites;
};

//! Where the core is cut: what the core .scad files need besides the STL paths
//! and the plan's magnet holes.
struct CoreLayout {
  double size = 0;                          //!< half-size of cutting boxes; exceeds the model
  std::optional<MouthLoop> mouth;           //!< clip the core below this plane
  std::vector<std::vector<PinSite>> sites;  //!< per cut face j (angle 360 j / K)
  int tiers = 1;                            //!< horizontal tiers of every section
  double z_min = 0, z_max = 0;              //!< the core's extent along z (below the mouth)
  std::vector<TierCut> cuts;                //!< tiers - 1 cuts, ascending (core_tier_cuts)
};

//! Something a tier cut and its pins keep clear of: a capsule around the segment a-b
//! (a core magnet hole).
struct Keepout {
  Vec3 a, b;
  double radius = 0;
};

//! Throws ConfigError naming the core.* key of a bad option.
void check_core_options(const CoreOptions& opt);

//! Pin sites on each cut face: the points of the core's cross-section farthest
//! apart among those with pin_length / 2 + pin_skin of material around them.
//! Throws ConfigError for bad options, GeometryError when the core is empty.
//! The number of tiers (opt.tiers, or the fewest that fit opt.bed when it is 0) and
//! the core's z extent are set here too.
CoreLayout core_layout(const ShellSurfaces& surfaces, const CoreOptions& opt);

//! The fewest tiers, 1 to kMaxCoreTiers, for which every section of `core` (below
//! the mouth plane and opt.flat_bottom_z), a wedge of 360 / opt.sections degrees cut
//! into equal tiers whose cuts may each move by kTierCutShift of a tier, fits the bed
//! in some axis-aligned orientation of its own box;
//! kMaxCoreTiers + 1 when none does (the core is too wide for the bed).
int fitting_tiers(const TriMesh& core, const CoreOptions& opt,
                  const std::optional<MouthLoop>& mouth);

//! The layout's tiers - 1 horizontal cuts: each as near its equal-tier height as it
//! can be (within kTierCutShift of a tier) while every keepout and every pin site of the
//! vertical faces keeps opt.pin_skin clear of it, with up to opt.pins_per_face pin
//! sites per wedge. `notes` receives a cut that had to cross something.
std::vector<TierCut> core_tier_cuts(const TriMesh& core, const CoreLayout& layout,
                                    const CoreOptions& opt, const std::vector<Keepout>& keep_clear,
                                    std::vector<std::string>& notes);

}  // namespace sherd
