#pragma once

#include <optional>

#include "sherd/mesh/mesh.h"
#include "sherd/mesh/raycast.h"
#include "sherd/search/search.h"

namespace sherd {

// Whether the shape is too small at this height for pieces min_size_across wide, from a
// sample of the fewest pieces the search falls back to (search.fewer_pieces: 3): their
// pieces are the widest any count gives (a piece's size goes as 1 / sqrt(count)), so when
// none of them is that wide, no count is. Taken from the outer surface seen from O, the
// sizes scale with mesh.height (the outer surface and O scale; the shell's thickness does
// not, but the size across is measured on the outermost points), so the height at which
// the fewest pieces would be wide enough follows from one sample.

//! What a sample of the fewest pieces says about the size rule at one height.
struct SizeBound {
  int pieces = 0;          //!< the count sampled
  int sampled = 0;         //!< candidates evaluated
  double widest = 0;       //!< their widest narrowest piece (the estimate), mm
  int passing = 0;         //!< of them, passing the estimate
  bool too_small = false;  //!< no candidate's narrowest piece is min_size_across wide
  double seconds = 0;      //!< wall time of the sample
};

//! The height (mm, rounded up to 10 mm) at which a shape whose widest narrowest piece is
//! `widest` at `height` would have it `margin` times `need`: sizes scale with the height.
double height_that_fits(double height, double widest, double need, double margin);

//! The widest narrowest piece that would be `margin` times short of `need` at the same
//! height, rounded down to a whole mm: the size rule the shape meets as it is (0: none).
double size_rule_that_fits(double widest, double margin);

//! Margin of the named height over the sample's widest: the other gates (one part,
//! magnets, pulled off the core) cost some candidates, and the build searches 60 candidates
//! per count after the first. Measured (full builds, verify and the independent checker):
//! at 1.3, man, homer thinned to 76 x 44 mm, two statuettes and a rod all pass with 4 to 7
//! pieces; at 1.2 a statuette fails (only 2 pieces pass) and homer gets 3.
inline constexpr double kHeightMargin = 1.3;

//! The smallest core width (the least side of its bounding box, mm) on which a pattern of
//! the fewest pieces found room for magnets of `diameter` with `edge_margin` around them,
//! measured on slim figures with the defaults (Ø6 mm, 4 mm margin): cores 44 to 50 mm wide
//! passed, 19 to 34 mm failed (homer thinned to 76 x 44 mm: 34 mm around the box centre, no
//! room at any count; 45 mm around its interior point, 5 pieces). Scaled with the magnet's
//! footprint (its diameter and two margins) for other magnets.
double core_width_for_magnets(double diameter, double edge_margin);

//! A core grown with the height to less than this share of core_width_for_magnets had no
//! room for magnets in every build measured (34 mm of 45 and less), so the height named for
//! the size rule grows further for its magnets at once.
inline constexpr double kCoreTooThin = 0.78;

//! The height (mm, rounded up to 10 mm) at which a core `core_width` wide at `height` would
//! be `need` wide: the outer surface scales with the height, the shell's thickness and the
//! clearance (`inset`: the core lies that far inside the outer surface) do not, so the core
//! grows faster than the height. 0 when the width is not positive.
double height_for_core(double height, double core_width, double need, double inset);

//! How far above mesh.max_height a remedy may lie and still be tried at the cap: a statuette
//! 31 mm across named 760 mm (the rule's margin 1.3) and at 600 mm (1.03) failed after 116 s,
//! where at 300 mm the verdict takes 15 s; at 1.2 a statuette got only 2 pieces.
inline constexpr double kCapSlack = 1.1;

//! What a verdict that no count of pieces passes says would change it.
struct Remedy {
  double height = 0;           //!< the height (mm) at which a count would pass; 0: none known
  bool interior = false;       //!< with that height, O at the interior point farthest from the
                               //!< surface (where O was at this height)
  bool interior_here = false;  //!< O at the interior point would give room at this height
  //! `height` is lower: the pieces are too large for print.bed at this height, and would fit
  //! there (tried only at the height "auto" starts at, before any growth).
  bool lower = false;
};

//! The height and centre of one prepare.
struct Shape {
  double height = 0;      //!< mm
  bool interior = false;  //!< O at the interior point farthest from the surface
};

//! Where `sherd build` prepares next after a verdict with remedy `r` at `now`, or none (the
//! verdict stands). O moves to the interior point first when that alone would give room and
//! mesh.centre is "auto" (`centre_auto`); the height grows only when it is "auto"
//! (`height_auto`), up to `max_height`: a remedy above it is tried at `max_height` when it is
//! at most kCapSlack above (its margin over the rule is then still 1.3 / 1.1), else not.
std::optional<Shape> next_shape(const Shape& now, const Remedy& r, bool height_auto,
                                double max_height, bool centre_auto);

//! The longest stretch (mm) of shell material along one ray from O, over the rays to `samples`
//! of the shell's vertices (the farthest half of them first): a ray from O lies in one sector,
//! so some piece holds it whatever the pattern. It grows with mesh.height in proportion (but for
//! the shell's thickness).
double longest_radial_run(const TriMesh& shell, const Bvh& bvh, int samples = 2000);

//! Samples `sample` candidates of `pieces` pieces (factory: a pattern of that many for a
//! seed) on the shell with the options' gates (estimate only, no exact check).
SizeBound size_bound(const PatternFactory& factory, const TriMesh& shell, const Bvh& bvh,
                     SearchOptions options, int pieces, int sample = 60);

}  // namespace sherd
