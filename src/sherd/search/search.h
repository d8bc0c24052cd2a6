#pragma once

#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "sherd/fracture/pattern.h"
#include "sherd/mesh/mesh.h"
#include "sherd/mesh/raycast.h"
#include "sherd/search/metrics.h"

namespace sherd {

//! Makes the unrotated pattern of a seed (e.g. make_pattern with rotation "none"); may throw.
using PatternFactory = std::function<Pattern(std::uint64_t seed)>;

struct Candidate;

//! Which candidates to try and how to judge them.
struct SearchOptions {
  int candidates = 500;          //!< seeds x rotations evaluated
  std::uint64_t first_seed = 1;  //!< seeds first_seed, first_seed + 1, ...
  bool rotate = true;            //!< random rotations of each seed (false: every seed unrotated)
  int rotations_per_seed = 10;   //!< with rotate: candidates per seed (rotation 0 included)
  int threads = 2;               //!< worker threads; the result does not depend on it
  int verify = 5;                //!< best candidates re-measured exactly before one is chosen
  //! Beyond `verify` (and grow_verify), candidates whose exact check found a piece in parts
  //! (PuzzleMetrics::parts_only: a cut of the shell, no magnets or pull-off measured): the
  //! grid joins parts less than a cell apart, so on a shape with limbs most of the estimate's
  //! passers can fall in parts, and checking a few would say nothing of the rest. The same for
  //! a piece too large for the print bed (PuzzleMetrics::too_large), which the grid does not see.
  int part_checks = 40;
  //! > 0: the exact checks stop when this many in a row found a piece in parts (none passed
  //! between; SearchResult::parts_stopped), so that a count whose pieces the estimate joins and
  //! the shell does not (a figure's limbs, a cell apart) is not checked over and over; a grown
  //! search does not grow then.
  int parts_in_a_row = 0;
  //! A candidate (seed, rotation index) to check exactly before the ranking's best: one that
  //! passed an earlier search's exact check with the same factory and metrics (the descent's).
  std::optional<std::pair<std::uint64_t, int>> check_first;
  MetricOptions metrics;
  const Bvh* core = nullptr;  //!< core mesh for the exact magnet check; null: clearance rule
  //! Candidates (seed, rotation index) not to choose: their rendered pieces failed verify.
  std::vector<std::pair<std::uint64_t, int>> rejected;
  //! > 0: when the first sample_candidates (whole seeds) have no candidate whose narrowest
  //! piece is wider than this (mm), the rest are not evaluated (SearchResult::gave_up).
  double give_up_below = 0;
  int sample_candidates = 60;
  //! true: the first sample_candidates (whole seeds) are evaluated and up to `verify` of their
  //! best checked exactly; the rest are evaluated, and up to grow_verify more (never one checked
  //! already) checked, only when none passed and every sampled candidate that passed the
  //! estimate was checked (or rejected). A few passers of a sample say little about the count;
  //! passers left unchecked after the best failed say the same of the others (camel without a
  //! star-shaped core: every check of 70 more candidates at 9, 7, 5 and 3 pieces locked).
  bool grow = false;
  int grow_verify = 5;
  //! Candidates of an earlier search with the same factory and metrics, in evaluation order
  //! (SearchResult::candidates): those with this search's seed and rotation are copied, not
  //! evaluated again.
  const std::vector<Candidate>* known = nullptr;
};

//! One evaluated candidate.
struct Candidate {
  std::uint64_t seed = 0;
  int rotation_index = 0;  //!< 0: unrotated; k: rotation drawn for (seed, k)
  Mat3 rotation;           //!< applied to the seed's pattern
  Vec3 euler_degrees;      //!< the same as pattern.rotation [rx, ry, rz]
  PuzzleMetrics metrics;   //!< the grid estimate
  std::string error;       //!< pattern generation failed: its message (then rejected)
  int rank = 0;            //!< 1 = best; passing candidates first
};

//! Every candidate in evaluation order, and the chosen one measured exactly.
struct SearchResult {
  std::vector<Candidate> candidates;
  std::vector<int> ranking;  //!< candidate indices, best first
  int chosen = -1;           //!< index of the best candidate that passed the exact check, -1: none
  PuzzleMetrics chosen_exact;  //!< its exact metrics (measure_metrics)
  Pattern chosen_pattern;      //!< its pattern, rotated
  std::vector<std::string>
      verify_notes;      //!< candidates that passed the estimate but not the exact check
  bool gave_up = false;  //!< only the sample was evaluated (SearchOptions::give_up_below)
  bool grown = false;    //!< SearchOptions::grow: the sample did not decide, all were evaluated
  int sample_passed =
      0;  //!< with a sample (grow or give_up_below): its candidates that passed the estimate
  int checked = 0;             //!< candidates measured exactly (measure_metrics)
  int in_parts = 0;            //!< of those, rejected for a piece in parts (not in verify_notes)
  bool parts_stopped = false;  //!< the checks stopped at SearchOptions::parts_in_a_row
  double seconds = 0;          //!< wall time of the whole search
  double grid_seconds = 0, evaluate_seconds = 0, verify_seconds = 0;  //!< its parts
};

//! The rotation of candidate (seed, k): identity for k = 0, else drawn from its own stream.
Mat3 candidate_rotation(std::uint64_t seed, int k);

//! Evaluates options.candidates patterns in parallel on the shell (closed,
//! O = origin), ranks them (pass first, then score, then seed and rotation)
//! and measures the best `verify` exactly until one passes. Deterministic for
//! any thread count. Throws ConfigError for bad options.
SearchResult search_patterns(const PatternFactory& factory, const TriMesh& shell, const Bvh& bvh,
                             const SearchOptions& options);

//! candidates.json: options, the chosen candidate, and every candidate with every metric.
nlohmann::json candidates_json(const SearchResult& result, const SearchOptions& options);
//! candidates.csv: one row per candidate in rank order.
std::string candidates_csv(const SearchResult& result);

}  // namespace sherd
