#pragma once

#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "sherd/fracture/pattern.h"
#include "sherd/mesh/bed_fit.h"
#include "sherd/mesh/mesh.h"
#include "sherd/mesh/raycast.h"
#include "sherd/mesh/topology.h"
#include "sherd/puzzle/magnets.h"
#include "sherd/puzzle/plan.h"
#include "sherd/search/metrics.h"
#include "sherd/verify/magnet_check.h"
#include "sherd/verify/verify.h"

namespace sherd {

//! One piece's magnets: as planned, and as measured on its STL.
struct PieceMagnets {
  int planned = 0;
  std::size_t placed = 0;
  bool base = false, engraved = false;
  //! The plan's problems ("plan: ..."), then what the STL showed.
  std::vector<std::string> problems;
  //! The holes found in the STL; none when not measured (no STL, empty
  //! sector, or the paper's construction, whose holes are not prisms).
  std::optional<MagnetCheck> measured;
};

//! What verify found on one piece besides its shape (VerifyReport::pieces).
struct PieceVerdict {
  std::optional<PieceMetrics> metrics;  //!< size across and outer area measured on the STL
  PieceMagnets magnets;
  bool print = true;  //!< printed on its own (not fused to the core, not an empty sector)
  //! The least share of the piece's points that run into the core when it is
  //! pulled straight off (pull_off_share); negative when not measured (no core).
  double pull_off_share = -1;
  //! How it lies best on the print bed (bed_fit.h); none when not measured (no bed, not printed).
  std::optional<BedFit> bed_fit;
  std::vector<std::string>
      warnings;  //!< reported, not failing (a locked piece without verify.pull_off)
  std::vector<std::string>
      problems;  //!< the magnets' and the quality gates' (shape problems are in the report)
};

//! The core or one core section.
struct CoreCheck {
  std::string name;
  bool present = false;
  TopologyReport topology;
  std::optional<BedFit> bed_fit;  //!< how it lies best on the print bed, when it is printed
  std::vector<std::string> problems;
  bool ok() const { return present && problems.empty(); }
};

//! Every check of a rendered puzzle.
struct PuzzleCheck {
  VerifyReport report;               //!< shapes, sectors and the volume sum
  std::vector<PieceVerdict> pieces;  //!< per report.pieces[i]
  std::vector<CoreCheck> core;
  std::size_t core_holes = 0;  //!< magnet holes in the core
  std::vector<std::string> core_hole_problems;
  //! Depth of each core hole in core.stl below the core's face (-1: not found);
  //! empty when there is no core surface to measure from.
  std::vector<double> core_hole_depths;
  bool ok() const;
};

struct PuzzleCheckOptions {
  VerifyOptions verify;
  MagnetOptions magnets;
  bool magnets_enabled = true;    //!< magnets.enabled: pieces need them when there is a core
  bool fused_base = false;        //!< base.fuse: base pieces print as part of the core
  double min_size_across = 50.8;  //!< mm, the size gate
  double max_elongation = 2;      //!< the sliver gate
  //! The .scad an STL is rendered from (same name); when set, an STL older
  //! than its .scad is out of date, a problem (a hand edit or a failed render).
  std::function<std::filesystem::path(const std::string&)> scad_of;
  //! The core's surface before its holes (mesh/core_surface.stl): when set and
  //! present, every core hole's depth in the core's STL is measured from it.
  std::filesystem::path core_surface;
  //! core.star_shaped: the core was cut to what O sees (for the advice when a piece is locked).
  bool star_shaped_core = true;
  //! verify.pull_off: a piece that cannot be pulled off the core fails (else a warning).
  bool require_pull_off = false;
  //! print.bed: every printed part (a piece, a core section, or the core when it is not cut
  //! into sections) must fit it as `sherd print` lays it; none: not checked.
  std::optional<Bed> bed;
  double bed_margin = 5;  //!< print.margin
};

//! Why a part this large does not fit `bed` with `margin` ("" when it fits), one line with
//! the fix: `fix` ("a lower mesh.height, or more pattern.pieces").
std::string bed_problem(const BedFit& fit, const Bed& bed, double margin, const std::string& fix);

//! Checks the STLs of a puzzle: each piece (its file `stl_of(name)`) for shape,
//! sector, magnet holes and the quality gates, on its own thread; the volume
//! sum; the core and its sections (`core_targets`, files `stl_of(name)`); the
//! core's holes. Never throws for a bad or missing STL: that is a problem.
PuzzleCheck check_puzzle(const Plan& plan, const Pattern& pattern, const TriMesh& shell,
                         const std::function<std::filesystem::path(const std::string&)>& stl_of,
                         const std::vector<std::string>& core_targets,
                         const PuzzleCheckOptions& opt);

}  // namespace sherd
