#pragma once

#include <functional>
#include <string>
#include <vector>

#include "sherd/base/vec3.h"
#include "sherd/mesh/bed_fit.h"
#include "sherd/mesh/mesh.h"
#include "sherd/search/search.h"

namespace sherd {

// Whether a shape's pieces fit print.bed, known before the shell is built: a sample of patterns
// cut from points of the artefact's surface as O sees them (each point in the fragment its
// direction from O falls in), every piece laid on the bed as `sherd print` lays it and measured
// across as the size rule measures it. Both scale with mesh.height, so one sample at one height
// says at which heights a pattern's pieces fit the bed and are wide enough: a bowl twice as wide
// as tall has pieces too large for the bed at 300 mm but not at 150, and a slim figure has none
// (wide enough only when grown, then too long for the bed).

//! One sampled pattern's pieces at the sampled height.
struct BedSample {
  double misfit = 0;     //!< its largest piece's bed_misfit (<= 1 fits)
  double narrowest = 0;  //!< its narrowest piece's size across, mm
  BedFit largest;        //!< how that largest piece lies best on the bed
};

//! A sample of patterns of one count at one height.
struct BedCount {
  int pieces = 0;
  std::vector<BedSample> samples;  //!< in the order sampled
  double seconds = 0;              //!< wall time
};

//! Points of `mesh` for the sample: its vertices (at most `count`, evenly strided) and `count`
//! points spread over its triangles by area (deterministic).
std::vector<Vec3> surface_points(const TriMesh& mesh, int count = 2000);

//! Samples `sample` patterns of `pieces` (factory: the unrotated pattern of a seed; seeds 1, 2,
//! ... with 4 rotations each, as the search draws them) on `points` (O at the origin). Each
//! piece holds its points and the same points `thickness` closer to O (the shell's inner face).
//! With `grid` (a closed artefact's, from O) the narrowest piece is the search's estimate on it
//! (its outline on the grid: the same as on the shell, whose outer surface it is); else the size
//! across of its points.
BedCount sample_bed_fit(const std::vector<Vec3>& points, const PatternFactory& factory, int pieces,
                        int sample, const Bed& bed, double margin, double thickness,
                        const ShellGrid* grid = nullptr);

//! The largest scale (of the sampled height) at most `most` at which some sampled pattern's
//! pieces fit the bed with `fit_margin` (its misfit times the scale at most fit_margin) and are
//! all `need` mm across: 0 when none is both at any scale. *best gets that pattern's index.
double fitting_scale(const BedCount& count, double need, double fit_margin, double most,
                     int* best = nullptr);

//! The index of the sampled pattern whose largest piece fits the bed best (-1: none sampled).
int least_misfit(const BedCount& count);

//! Makes the unrotated pattern of `pieces` pieces for a seed.
using CountFactory = std::function<Pattern(int pieces, std::uint64_t seed)>;

//! What height_for_bed weighs.
struct HeightRule {
  Bed bed;                  //!< print.bed
  double margin = 5;        //!< print.margin
  double thickness = 10;    //!< shell.thickness: the inner face lies this far in
  double need = 50.8;       //!< search.min_size_across
  int pieces = 16;          //!< pattern.pieces
  int fewest = 3;           //!< the fewest pieces the search falls back to
  int sample = 16;          //!< patterns sampled per count
  bool height_auto = true;  //!< mesh.height "auto": the height may be lowered (or grown)
  double max_height = 600;  //!< with height_auto: the tallest the build grows to
  //! The least side of the core O sees at the sampled height (estimated; 0: unknown), how far
  //! inside the outer surface it lies, and the width it needs for magnets (0: no magnets): the
  //! build grows a slim figure further for its core's magnets (size_bound.h).
  double core_width = 0, inset = 10.5, magnet_core_width = 0;
  //! The largest scale at which the core's sections fit the bed lying flat (0: not known): a wide
  //! bowl's core is as wide as the bowl, less the inset.
  double core_scale = 0;
};

//! The largest scale at which each of 4 core sections (quarters cut through O, up to `reach_x`
//! and `reach_y` mm from it at the sampled height, less `inset`) fits `bed` with `margin` lying
//! flat (core.tiers cuts them across for its height).
double core_section_scale(double reach_x, double reach_y, double inset, const Bed& bed,
                          double margin);

//! The sampled pattern's largest piece in fits less than this times too large may still fit when
//! cut from the shell (the sample's points are the surface's, the inner face is moved along the
//! ray, not the normal): a verdict that no height fits needs more. Measured in its tests.
inline constexpr double kBedTolerance = 1.1;

//! A lowered height keeps the sample's best pattern this far inside the bed (as the search's
//! lowering: O and the core move with the height).
inline constexpr double kBedFitMargin = 0.97;

//! And its narrowest piece this times search.min_size_across: the other gates cost some.
inline constexpr double kBedSizeMargin = 1.1;

//! What the sample says of mesh.height.
struct HeightForBed {
  //! Where to prepare: the sampled height, or (mesh.height "auto") the highest lower one, in whole
  //! 10 mm, at which a sampled pattern's pieces fit the bed and are wide enough. 0: no height
  //! fits both (auto), or the sampled height's pieces are too large for the bed (a fixed one).
  double height = 0;
  int pieces = 0;      //!< the count whose sample decided it
  int sampled = 0;     //!< patterns sampled, over every count
  BedFit largest;      //!< at the sampled height: the largest piece of the pattern that decided
  double grown = 0;    //!< height 0 after growing: the height the size rule needed
  double seconds = 0;  //!< wall time
};

//! Samples patterns of rule.pieces, and of fewer down to rule.fewest, on `points` (the
//! artefact's surface at `height` mm tall, O at the origin) and says where to prepare. The
//! sampled height is kept when a pattern of some count may fit the bed there (within
//! kBedTolerance: the search checks it exactly), or when the size rule would grow the shape to
//! a height where one may (the build finds out); it is lowered when every sampled pattern is
//! clearly too large there and a lower height fits one that is wide enough; 0 when no height
//! fits both (with kBedTolerance; after a growth, at the height the build would grow to), or a
//! fixed height's pieces are too large.
HeightForBed height_for_bed(const std::vector<Vec3>& points, double height,
                            const CountFactory& factory, const HeightRule& rule);

}  // namespace sherd
