#pragma once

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

//! Samples `sample` candidates of `pieces` pieces (factory: a pattern of that many for a
//! seed) on the shell with the options' gates (estimate only, no exact check).
SizeBound size_bound(const PatternFactory& factory, const TriMesh& shell, const Bvh& bvh,
                     SearchOptions options, int pieces, int sample = 60);

}  // namespace sherd
