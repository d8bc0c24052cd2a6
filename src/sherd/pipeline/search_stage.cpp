// `sherd search` and pattern.seed "auto": the paper's "generate a large number
// of solutions automatically and then pick up the best", measured, not by eye.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <map>
#include <optional>
#include <regex>

#include "sherd/base/cancel.h"
#include "sherd/base/errors.h"
#include "sherd/fracture/pattern.h"
#include "sherd/mesh/measure.h"
#include "sherd/mesh/raycast.h"
#include "sherd/mesh/read_mesh.h"
#include "sherd/pipeline/layout.h"
#include "sherd/pipeline/options.h"
#include "sherd/pipeline/pipeline.h"
#include "sherd/pipeline/solidify.h"
#include "sherd/pipeline/stage_util.h"
#include "sherd/puzzle/plan.h"
#include "sherd/report/contact_sheet.h"
#include "sherd/scad/emit.h"
#include "sherd/search/bed_height.h"
#include "sherd/search/search.h"
#include "sherd/search/size_bound.h"

namespace sherd {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;

SearchOptions search_options(const Config& c) {
  SearchOptions o;
  o.candidates = c.at("search.candidates").get<int>();
  o.first_seed = c.at("search.first_seed").get<std::uint64_t>();
  o.rotations_per_seed = c.at("search.rotations_per_seed").get<int>();
  o.rotate = o.rotations_per_seed > 1;
  o.metrics.min_size_across = c.at("search.min_size_across").get<double>();
  o.metrics.require_pull_off = pull_off_required(c);
  o.metrics.max_elongation = c.at("search.max_elongation").get<double>();
  o.metrics.require_one_component = c.at("search.require_one_component").get<bool>();
  // Loose parts that touch a neighbour go to it after the render (pattern.adopt; not with a kerf).
  o.metrics.adopt_loose =
      c.at("pattern.adopt").get<bool>() && c.at("sector.kerf").get<double>() <= 0;
  o.metrics.require_magnets =
      c.at("search.require_magnets").get<bool>() && c.at("magnets.enabled").get<bool>();
  o.metrics.spike_width = c.at("search.spike_width").get<double>();
  o.metrics.magnets = magnet_options(c);
  o.metrics.magnets.core_cut = core_mouth_cut(Layout(c.output()));
  o.metrics.kerf = c.at("sector.kerf").get<double>();
  const PrintOptions print = print_options(c);
  o.metrics.bed = print.bed;
  o.metrics.bed_margin = print.margin;
  return o;
}

// The commonest reason a piece of the candidates was rejected, without the piece's name.
std::string commonest_reason(const SearchResult& r) {
  std::map<std::string, int> reasons;
  for (const auto& cand : r.candidates)
    for (const auto& why : cand.metrics.reasons)
      ++reasons[why.substr(why.find(':') == std::string::npos ? 0 : why.find(':') + 2)];
  std::string best;
  int most = 0;
  for (const auto& [why, n] : reasons)
    if (n > most) most = n, best = why;
  return best;
}

// Where a search's time went (for the log: a user sees progress, a developer the budget).
std::string cost(const SearchResult& r) {
  return fmt::format(
      "{} estimated in {:.1f} s, {} checked exactly{} in {:.1f} s, grid {:.1f} s",
      r.candidates.size(), r.evaluate_seconds, r.checked,
      r.in_parts > 0 ? fmt::format(" ({} of them a piece in parts as cut)", r.in_parts) : "",
      r.verify_seconds, r.grid_seconds);
}

std::pair<double, std::string> too_large_piece(const std::string& note);

// What the search for fewer pieces saw: the counts it tried, best first by count.
struct Descent {
  struct Count {
    int pieces = 0;
    double narrowest = 0;  //!< the widest narrowest piece of its candidates (the estimate), mm
    int estimated = 0;     //!< candidates that passed the estimate
    int locks = 0, magnets = 0;  //!< of those checked exactly: a piece locks, lacks magnet room
  };
  std::vector<Count> counts;
  std::pair<int, std::string> fewest{0, ""};  //!< the smallest count tried, its commonest reason
  int locks = 0, magnets = 0, checked = 0;    //!< over every exact check of the descent
  int too_large = 0;                          //!< of them, a piece larger than print.bed
  //! The least, over them, of the largest piece's longest side, and its size ("W x D x H mm").
  std::pair<double, std::string> least_too_large{0, ""};
  int estimated = 0;       //!< candidates estimated over the descent
  double seconds = 0;      //!< wall time of the descent's searches
  std::vector<int> tried;  //!< the counts searched, in order
  std::vector<Candidate>
      found;  //!< the candidates of the count that passed (the search there reuses them)
  std::optional<std::pair<std::uint64_t, int>> chosen;  //!< the one of them that passed
  //! Counts an exact check's note that names a piece too large for the bed.
  void add_too_large(const std::string& note) {
    const auto piece = too_large_piece(note);
    if (piece.first <= 0) return;
    ++too_large;
    if (least_too_large.first == 0 || piece.first < least_too_large.first) least_too_large = piece;
  }
};

bool locks_onto_core(const std::string& note) {
  return note.find("cannot be pulled off") != std::string::npos;
}
bool lacks_magnet_room(const std::string& note) {
  return note.find("magnets (") != std::string::npos;
}
// The size lying its best way ("W x D x H mm") of the largest piece a note names too large for
// the bed ("piece_03: 400 x 120 x 90 mm lying its best way, larger than print.bed ..."), with
// its longest side; 0 and "" for none.
std::pair<double, std::string> too_large_piece(const std::string& note) {
  static const std::regex size(R"(: (([0-9.]+) x ([0-9.]+) x ([0-9.]+) mm) lying its best way)");
  std::pair<double, std::string> largest{0, ""};
  for (auto it = std::sregex_iterator(note.begin(), note.end(), size); it != std::sregex_iterator();
       ++it) {
    double longest = 0;
    for (int k = 2; k <= 4; ++k) longest = std::max(longest, std::stod((*it)[k].str()));
    if (longest > largest.first) largest = {longest, (*it)[1].str()};
  }
  return largest;
}

// How much too large a piece of this size lying its best way ("244 x 139 x 202 mm", width >=
// depth) is for print.bed less its margins (as bed_misfit): <= 1 fits; 0 when unreadable.
double best_misfit(const std::string& size, const PrintOptions& print) {
  double w = 0, d = 0, h = 0;
  if (std::sscanf(size.c_str(), "%lf x %lf x %lf", &w, &d, &h) != 3) return 0;
  const double wx = print.bed.x - 2 * print.margin, wy = print.bed.y - 2 * print.margin;
  if (!(wx > 0 && wy > 0 && print.bed.z > 0)) return 0;
  return std::max(h / print.bed.z, std::min(std::max(w / wx, d / wy), std::max(d / wx, w / wy)));
}

// Each candidate: the configured pattern of `pieces` pieces with another seed, unrotated (the
// search rotates).
PatternFactory candidate_factory(const Config& c, int pieces) {
  return [&c, pieces](std::uint64_t seed) {
    Config copy = c;
    copy.values["pattern"]["seed"] = seed;
    copy.values["pattern"]["pieces"] = pieces;
    copy.values["pattern"]["rotation"] = "none";
    return make_pattern(copy);
  };
}

// Exact checks the search for fewer pieces makes at most, over all its counts: each count
// checks up to 47 (grown), and a slim figure's can take seconds each.
constexpr int kDescentChecks = 150;

// Exact checks in a row that find a piece in parts as cut after which the search for fewer
// pieces stops checking a count (SearchOptions::parts_in_a_row): the estimate joins what the
// shell does not, again and again (a figure of overlapping parts: 44 of 45 checks at 4 pieces in
// parts, 139 s). Of the passes seen over the dev scans' logs, none came after more than 8 checks
// in parts.
constexpr int kDescentPartsInARow = 12;

// The largest number of pieces below `pieces` for which a short search finds a
// passing pattern, or 0: what to suggest when none at `pieces` passes (`first`:
// the search at `pieces`). *seen gets what each count tried gave.
// A count of 3 or more (what search.fewer_pieces takes) whose first 60 candidates'
// passers of the estimate all fail the exact check (a piece locks onto the core, or
// its magnets find no room on it) grows to every candidate before fewer pieces are
// tried: a few of 60 say little about the count (camel, 9 pieces cut as is: 1 of 60
// passes the estimate and locks; of 500, 2 do and the first passes). A count whose
// sample has passers left after its best 2 fail is not grown: camel without a
// star-shaped core grew 9, 7, 5 and 3 pieces (3 to 60 of 60 passers each) and all 20
// more checks locked, 150 of its 194 s. Fewer pieces are tried after a lock too: the
// lock is the pattern's, not the shape's (camel: 7 and 6 pieces pass).
int most_pieces_that_pass(const Config& c, const RunFlags& flags, const TriMesh& shell,
                          const Bvh& bvh, SearchOptions opt, int pieces, const SearchResult& first,
                          Descent* seen) {
  const int all_candidates = opt.candidates;
  opt.sample_candidates = std::min(opt.candidates, 60);
  opt.give_up_below = 0;
  opt.verify = 2;
  opt.grow_verify = 5;
  opt.parts_in_a_row = kDescentPartsInARow;
  const int step = std::max(1, pieces / 8);
  // The counts whose pieces are too small for min_size_across even at twice the size's
  // scaling are skipped: a piece's size goes as 1 / sqrt(count), so at count m the best
  // narrowest piece seen at count n would be about narrowest sqrt(n / m).
  auto widest = [](const SearchResult& r) {
    double narrowest = 0;
    for (const auto& cand : r.candidates)
      narrowest = std::max(narrowest, cand.metrics.min_size_across);
    return narrowest;
  };
  // A search that gave up after its sample saw fewer candidates: its best is scaled as the
  // best of 500 may be (1.24 times the first 60's, measured), so no count is skipped for it.
  auto largest_fitting = [&](const SearchResult& r, int n) {
    const double narrowest = widest(r) * (r.gave_up ? 1.25 : 1.0);
    const double need = opt.metrics.min_size_across;
    if (need <= 0 || narrowest >= need) return n;
    return static_cast<int>(std::floor(2 * n * (narrowest / need) * (narrowest / need)));
  };
  int next = std::min(pieces - 1, largest_fitting(first, pieces));
  // 3 pieces, the fewest the build falls back to, is never stepped over: the scaling's guess
  // from a count above it can be wrong (the faerie at 300 mm: 4 pieces were 30 mm across, the
  // guess 2 pieces, yet 3 were 55 mm).
  auto after = [&](int n) {
    const int m = std::min(n - step, next);
    return n > 3 && m < 3 ? 3 : m;
  };
  for (int n = next; n >= 2; n = after(n)) {
    cancel::throw_if_cancelled("search");
    PatternFactory factory = candidate_factory(c, n);
    // Counts of 3 or more (what search.fewer_pieces takes) grow to every candidate when the
    // sample's passers all fail the exact check (SearchOptions::grow).
    opt.grow = n >= 3;
    opt.candidates = opt.grow ? all_candidates : opt.sample_candidates;
    SearchResult r = search_patterns(factory, shell, bvh, opt);
    Descent::Count k{n, widest(r), 0, 0, 0};
    for (const auto& cand : r.candidates) k.estimated += cand.metrics.pass;
    std::size_t too_large = 0;  // exact checks that found a piece larger than print.bed
    for (const auto& note : r.verify_notes) {
      k.locks += locks_onto_core(note);
      k.magnets += lacks_magnet_room(note);
      seen->add_too_large(note);
      too_large += too_large_piece(note).first > 0;
    }
    seen->tried.push_back(n);
    seen->estimated += static_cast<int>(r.candidates.size());
    seen->checked += r.checked;
    seen->seconds += r.seconds;
    const std::string grown =
        r.grown ? fmt::format(" (the first {} had {}, each checked)", opt.sample_candidates,
                              r.sample_passed)
        : r.parts_stopped ? fmt::format(" (checks stopped after {} in a row fell in parts as cut)",
                                        opt.parts_in_a_row)
                          : std::string();
    stage::say(flags,
               fmt::format("search: {} pieces: {} of {} candidates pass the estimate{}, {} "
                           "of {} checked exactly lock onto the core{} ({})",
                           n, k.estimated, r.candidates.size(), grown, k.locks,
                           r.verify_notes.size(), r.chosen >= 0 ? "; one passes" : "", cost(r)));
    seen->counts.push_back(k);
    // Locks at 2 pieces (a count the build does not fall back to) do not make the verdict: a
    // figure whose limbs every count of 3 or more cuts into parts locks at 2 (sydney).
    if (n >= 3) seen->locks += k.locks;
    seen->magnets += k.magnets;
    if (r.chosen >= 0) {
      seen->chosen = std::pair{r.candidates[static_cast<std::size_t>(r.chosen)].seed,
                               r.candidates[static_cast<std::size_t>(r.chosen)].rotation_index};
      seen->found = std::move(r.candidates);
      return n;
    }
    // Fewer pieces are larger: when every pattern checked here has a piece too large for the
    // bed, fewer pieces would not fit it either (man at 460 mm: 87 checks, 129 s, none fit).
    if (too_large > 0 && too_large == r.verify_notes.size()) {
      stage::say(flags, fmt::format("search: {} pieces: each of the {} checked exactly has a piece "
                                    "larger than print.bed; fewer pieces are larger still",
                                    n, too_large));
      seen->fewest = {n, commonest_reason(r)};
      break;
    }
    seen->fewest = {n, commonest_reason(r)};
    next = largest_fitting(r, n);
    // A budget of exact checks, counted, not timed (the same verdict on any machine): the
    // counts tried so far say what fails.
    if (seen->checked >= kDescentChecks && after(n) >= 2) {
      stage::say(flags, fmt::format("search: fewer pieces: {} exact checks over counts {} found "
                                    "none that passes; fewer are not tried (a budget of {})",
                                    seen->checked, fmt::join(seen->tried, ", "), kDescentChecks));
      break;
    }
  }
  return 0;
}

// "; try --centre interior ..." when O is the box centre (mesh.centre "auto" kept it: deep enough
// for a core hole) but the closed artefact's interior point farthest from its surface is much
// deeper: the core around it is thicker (homer thinned to 76 x 44 mm at 510 mm tall: 34 mm wide
// around the box centre, no magnet room at any count; 45 mm around the interior point, 5 pieces
// pass). Else "".
std::string deeper_centre(const Config& c) {
  const Layout out(c.output());
  if (c.at("mesh.centre") != "auto" || !fs::exists(out.artefact()) ||
      !fs::exists(out.mesh_report()))
    return "";
  const json report = stage::read_json(out.mesh_report(), "prepare");
  if (!report.value("centre_note", "").empty() || report.value("boundary_edges", 1) != 0) return "";
  const TriMesh artefact = read_mesh(out.artefact());
  const Bvh bvh = build_bvh(artefact);
  const double here = distance_to_surface(bvh, Vec3{});
  const double deepest = distance_to_surface(bvh, farthest_interior_point(artefact, bvh));
  if (deepest < 1.2 * here) return "";
  return fmt::format("; try --centre interior (O {:.0f} mm deep, not {:.0f}: a thicker core)",
                     deepest, here);
}

// Whether prepare kept the core whole because O lies outside it (core.star_shaped could not
// cut it to what O sees: pieces lock onto its parts hidden from O).
bool core_not_around_o(const Config& c) {
  const Layout out(c.output());
  if (!fs::exists(out.mesh_report())) return false;
  const json report = stage::read_json(out.mesh_report(), "prepare");
  const json solid = report.value("solidify", json::object());
  for (const auto& note : solid.value("repairs", json::array()))
    if (note.is_string() &&
        note.get<std::string>().find("O does not lie inside it") != std::string::npos)
      return true;
  return false;
}

// Whether O left the box centre for the interior point farthest from the surface (mesh.centre
// "auto": the box centre lay outside the solid or too near its surface): taller, the box
// centre may be deep enough for that rule but not for magnets on the thin core around it (a
// leg's), so a remedy with a larger height keeps O where it is now.
bool centre_moved(const Config& c) {
  const Layout out(c.output());
  return c.at("mesh.centre") == "auto" && fs::exists(out.mesh_report()) &&
         !stage::read_json(out.mesh_report(), "prepare").value("centre_note", "").empty();
}

// The shell's thickness and clearance: how far inside the outer surface the core lies.
double core_inset(const Config& c) {
  return c.at("shell.thickness").get<double>() + c.at("shell.clearance").get<double>();
}

// The least side of the core's bounding box, mm (0: no core).
double core_width(const Vec3& core_size) {
  return std::min({core_size.x, core_size.y, core_size.z});
}

// The height at which the core O sees would have room for magnets (0: no core, or no height
// the config takes).
double height_for_magnets(const Config& c, double height, const Vec3& core_size) {
  const MagnetOptions m = magnet_options(c);
  const double taller =
      height_for_core(height, core_width(core_size),
                      core_width_for_magnets(m.diameter, m.edge_margin), core_inset(c));
  return taller <= 3000 ? taller : 0;
}

// "--height N", and, when mesh.height "auto" let the build try heights up to a cap below N,
// why it did not: its cap.
std::string taller_flag(double taller, bool interior, const RunFlags& flags) {
  return fmt::format("--height {:g}{}{}", taller, interior ? " --centre interior" : "",
                     flags.max_height > 0 && taller > flags.max_height
                         ? fmt::format(" (over mesh.max_height {:g})", flags.max_height)
                         : "");
}

// Why no count of pieces has room for magnets, and what would: the core O sees is
// small or thin (a thin figure), so every piece's inner face on it is; the best pattern's
// shortfall says what magnet size or edge margin would give its pieces room (a
// different magnet is a different part to buy, so it is named, never changed). *remedy gets
// the height at which the core would be wide enough, and whether O at the interior point
// alone would do.
std::string magnet_room_fix(const Config& c, const RunFlags& flags, const SearchResult& r,
                            const Vec3& core_size, const std::pair<int, std::string>& fewest,
                            Remedy* remedy) {
  const MagnetOptions m = magnet_options(c);
  // The candidate nearest to having room: the least, over candidates, of its largest shortfall.
  double short_by = 0;
  for (const Candidate& cand : r.candidates) {
    double worst = 0;
    for (const PieceMetrics& p : cand.metrics.pieces)
      if (!p.empty && p.magnets_fit < m.k_min)
        worst = std::max(worst, p.magnet_margin > -(m.edge_margin + m.diameter)
                                    ? -p.magnet_margin
                                    : std::numeric_limits<double>::infinity());
    if (worst > 0 && (short_by == 0 || worst < short_by)) short_by = worst;
  }
  std::string fix = deeper_centre(c);
  const double height = mesh_height(c);
  const double taller = height_for_magnets(c, height, core_size);
  *remedy = Remedy{taller > height ? taller : 0, centre_moved(c), !fix.empty()};
  if (taller > height)
    fix += fmt::format("; try {} (a core {:.0f} mm wide)", taller_flag(taller, false, flags),
                       core_width_for_magnets(m.diameter, m.edge_margin));
  const double diameter = std::floor(m.diameter - 2 * short_by);
  if (short_by > 0 && diameter >= 2)
    fix += fmt::format("; Ø{:.0f} mm magnets (magnets.diameter) fit the nearest pattern", diameter);
  return fmt::format(
      "no count of pieces passes: the core O sees is only {:.0f} x {:.0f} x {:.0f} mm (a thin "
      "figure, shell.thickness {} mm): no room for magnets{}{}",
      core_size.x, core_size.y, core_size.z, c.at("shell.thickness").get<double>(), fix,
      fewest.first > 0 ? fmt::format("; at {} pieces: {}", fewest.first, fewest.second) : "");
}

// The height a remedy of `taller` mm has the build prepare at (next_shape): that one with a fixed
// height (the line names it), up to mesh.max_height with "auto"; 0 for none.
double grown_height(const RunFlags& flags, double taller) {
  if (flags.max_height <= 0 || taller <= flags.max_height) return taller;
  return taller <= flags.max_height * kCapSlack ? flags.max_height : 0;
}

// How much larger than print.bed a piece must be, measured at a height below the one the build
// would grow to, to say it would not fit there: O and the core move with the height, the outer
// surface scales with it.
constexpr double kGrownBedSlack = 1.03;

// Before the build grows a shape too small for the size rule (`pieces` of it at best `widest`
// mm across at this height) to `grown` mm: whether a pattern wide enough there would fit
// print.bed. Sizes scale with the height, so a search here with the size rule and the bed scaled
// by height / grown says so without a prepare there (a slim figure whose piece from O to its feet
// is longer than the bed: the faerie, grown to 480 mm, checked 31 patterns, all too large, in
// 10 minutes). The most pieces wide enough there are tried first, since fewer are larger. Throws
// when every pattern checked has a piece too large; returns when one fits or something else
// decides (a piece in parts, none wide enough).
void check_bed_when_grown(const Config& c, const RunFlags& flags, const TriMesh& shell,
                          const Bvh& bvh, SearchOptions opt, int pieces, double widest,
                          double height, double grown) {
  if (!opt.metrics.bed || grown <= height || widest <= 0) return;
  const PrintOptions print = print_options(c);
  // A run out from O longer than the bed at that height: check_growth says so in its own line.
  if (longest_radial_run(shell, bvh) * grown / height > longest_on_bed(print.bed, print.margin))
    return;
  const double shrink = height / grown, need = opt.metrics.min_size_across;
  opt.metrics.min_size_across = need * shrink;
  opt.metrics.bed =
      Bed{print.bed.x * shrink / kGrownBedSlack, print.bed.y * shrink / kGrownBedSlack,
          print.bed.z * shrink / kGrownBedSlack};
  opt.metrics.bed_margin = print.margin * shrink / kGrownBedSlack;
  opt.metrics.require_magnets = false;  // the core does not scale with the height
  opt.metrics.require_pull_off = false;
  opt.core = nullptr;
  opt.candidates = opt.sample_candidates;
  opt.give_up_below = 0;
  opt.grow = false;
  opt.known = nullptr;
  opt.check_first = std::nullopt;
  opt.rejected.clear();
  opt.verify = 5;
  opt.part_checks = 10;
  const double there = widest / shrink;  // the widest narrowest piece there, mm
  const int most =
      std::max(pieces, static_cast<int>(std::floor(pieces * (there / need) * (there / need))));
  for (int n = most + 1; n >= pieces; --n) {
    cancel::throw_if_cancelled("search");
    const SearchResult r = search_patterns(candidate_factory(c, n), shell, bvh, opt);
    if (r.chosen >= 0 || r.in_parts > 0) return;
    if (r.verify_notes.empty()) continue;  // none wide enough: fewer pieces are wider
    std::pair<double, std::string> least{0, ""};
    for (const auto& note : r.verify_notes) {
      const auto piece = too_large_piece(note);
      if (piece.first <= 0) return;  // another gate failed: not this verdict
      if (least.first == 0 || piece.first < least.first) least = piece;
    }
    double w = 0, d = 0, h = 0;
    std::sscanf(least.second.c_str(), "%lf x %lf x %lf", &w, &d, &h);
    stage::say(flags, fmt::format("search: at {:g} mm, {} pieces would be {:g} mm across; of "
                                  "those wide enough, {} checked exactly, each has a piece too "
                                  "large for print.bed there ({:.1f} s)",
                                  grown, n, need, r.checked, r.seconds));
    throw NoCountPasses(
        fmt::format(
            "search: at {:g} mm tall the shape is too small for {:g} mm pieces, and at "
            "{:g} mm, where {} pieces would be, each has a piece too large for the {:g} x {:g} x "
            "{:g} mm print.bed (at best {:.0f} x {:.0f} x {:.0f} mm): set print.bed to "
            "your printer's, or a smaller search.min_size_across",
            height, need, grown, n, print.bed.x, print.bed.y, print.bed.z, w / shrink, d / shrink,
            h / shrink),
        Remedy{}, "its pieces would be larger than print.bed");
  }
}

// Grown to `grown` mm for the size rule (mesh.height "auto"), would any pattern's pieces be wide
// enough and fit print.bed? A sample of the fewest pieces (the widest) and of the asked count on
// the shell, scaled by the growth, says so before the shape is prepared and searched again:
// when none would, the build stops here in one line (a slim figure: man grown to 460 mm, every
// pattern checked there had a piece too large, 85 s in).
void check_grown_bed(const Config& c, const RunFlags& flags, const TriMesh& shell, const Bvh& bvh,
                     const SearchOptions& opt, double height, double grown) {
  const PrintOptions print = print_options(c);
  const ShellGrid grid =
      make_shell_grid(shell, bvh, opt.metrics.grid, opt.metrics.facing_cosine, opt.threads);
  const std::vector<Vec3> points = surface_points(shell);
  const double g = grown / height, need = opt.metrics.min_size_across;
  const int pieces = c.at("pattern.pieces").get<int>();
  double least = 0;
  BedFit best;
  int sampled = 0;
  for (int n : {3, (3 + pieces) / 2}) {
    const BedCount count =
        sample_bed_fit(points, candidate_factory(c, n), n, 16, print.bed, print.margin, 0, &grid);
    sampled += static_cast<int>(count.samples.size());
    for (const BedSample& s : count.samples)
      if (s.narrowest * g >= need && (least == 0 || s.misfit < least))
        least = s.misfit, best = s.largest;
  }
  stage::say(flags, fmt::format("search: grown to {:g} mm, the best of {} patterns sampled whose "
                                "pieces would be wide enough has a piece of about {:.0f} x {:.0f} "
                                "x {:.0f} mm lying its best way",
                                grown, sampled, best.width * g, best.depth * g, best.height * g));
  if (least == 0 || least * g <= kBedTolerance) return;
  throw NoCountPasses(
      fmt::format("search: no height fits both: at {:g} mm, where 3 pieces would be {:g} mm "
                  "across, the best pattern has a piece of about {:.0f} x {:.0f} x {:.0f} mm lying "
                  "its best way, larger than the {:g} x {:g} x {:g} mm print.bed; set print.bed to "
                  "your printer's, or a smaller search.min_size_across",
                  grown, need, best.width * g, best.depth * g, best.height * g, print.bed.x,
                  print.bed.y, print.bed.z),
      Remedy{}, "its pieces are larger than print.bed");
}

// The fast verdict on a shape too small for the size rule at this height (a slim figure):
// when no pattern of the asked count passes, a sample of the fewest pieces the search falls
// back to (3) says whether any count can meet the rule, before the other counts are searched.
// Throws with the height at which they would; returns when the fewest pieces are wide enough
// (the search for fewer pieces goes on). That height also gives the core room for magnets
// when the core, grown with it, would still be far too thin for them (a slim figure's: the
// core grows faster than the height, but from little).
void check_size_rule(const Config& c, const RunFlags& flags, const TriMesh& shell, const Bvh& bvh,
                     const SearchOptions& opt, const SearchResult& first, const Vec3& core_size) {
  const int pieces = c.at("pattern.pieces").get<int>();
  const int fewest = 3;
  const double need = opt.metrics.min_size_across;
  if (pieces <= fewest || need <= 0) return;
  PatternFactory factory = candidate_factory(c, fewest);
  const SizeBound b = size_bound(factory, shell, bvh, opt, fewest, opt.sample_candidates);
  stage::say(flags, fmt::format("search: {} pieces: the widest narrowest piece of {} candidates is "
                                "{:.1f} mm ({:.1f} s)",
                                fewest, b.sampled, b.widest, b.seconds));
  if (!b.too_small) return;
  double widest_first = 0;
  for (const Candidate& cand : first.candidates)
    widest_first = std::max(widest_first, cand.metrics.min_size_across);
  const double height = mesh_height(c);
  double taller = height_that_fits(height, b.widest, need, kHeightMargin);
  if (taller > 3000) return;  // no height the config takes: the search says what else fails
  const double inset = core_inset(c), width = core_width(core_size);
  const MagnetOptions m = magnet_options(c);
  if (width > 0 && (width + 2 * inset) * taller / height - 2 * inset <
                       kCoreTooThin * core_width_for_magnets(m.diameter, m.edge_margin))
    taller = std::max(taller, height_for_magnets(c, height, core_size));
  // The height the build would grow to (next_shape): its pieces must fit print.bed there. One
  // verdict says so: with mesh.height "auto" a sample of patterns on the shell's points (the
  // search with the bed and the size rule scaled said the same for the scarecrow and sydney, in
  // 12 and 15 s where the sample took 2.6 and 5.3, when both ran one after the other); with a
  // fixed height that search (the line names the height, no cap).
  if (flags.max_height > 0 && taller <= flags.max_height * kCapSlack)
    check_grown_bed(c, flags, shell, bvh, opt, height, std::min(taller, flags.max_height));
  else
    check_bed_when_grown(c, flags, shell, bvh, opt, fewest, b.widest, height,
                         grown_height(flags, taller));
  const bool moved = centre_moved(c);
  throw NoCountPasses(
      fmt::format("search: no count of pieces passes: at {:g} mm tall the shape is too small: "
                  "even at {} pieces the widest narrowest piece is {:.1f} mm (need {:g}); try {} "
                  "({} is the fewest the search uses, more are narrower; at {} pieces: {:.0f} mm; "
                  "{} candidates of each)",
                  height, fewest, b.widest, need, taller_flag(taller, moved, flags), fewest, pieces,
                  widest_first, b.sampled),
      Remedy{taller, moved, false}, fmt::format("the shape is too small for {:g} mm pieces", need));
}

// Stops at once when a run of the shell straight out from O is longer than any part that fits
// print.bed: whatever the pattern, the piece holding it does not fit.
void check_reach(const Config& c, const RunFlags& flags, const TriMesh& shell, const Bvh& bvh) {
  const PrintOptions print = print_options(c);
  const double run = longest_radial_run(shell, bvh);
  const double reach = longest_on_bed(print.bed, print.margin);
  stage::say(flags, fmt::format("search: the shell's longest run straight out from O is {:.0f} mm "
                                "(print.bed takes {:.0f} mm corner to corner)",
                                run, reach));
  if (run <= reach) return;
  throw ConfigError(fmt::format(
      "search: at {:g} mm tall the shell runs {:.0f} mm straight out from O, one piece whatever "
      "the pattern, longer than the {:g} x {:g} x {:g} mm print.bed takes corner to corner ({:.0f} "
      "mm); set print.bed to your printer's, or a lower mesh.height",
      mesh_height(c), run, print.bed.x, print.bed.y, print.bed.z, reach));
}

// The search at c's count of pieces; `known`: candidates the descent evaluated at that count.
Pattern search_count(const Config& c, const RunFlags& flags, const std::vector<Candidate>* known,
                     std::optional<std::pair<std::uint64_t, int>> passed = std::nullopt) {
  auto say = [&](const std::string& line) { stage::say(flags, line); };
  Layout out(c.output());
  if (flags.settled_pieces > 0 && flags.settled_pieces < c.at("pattern.pieces").get<int>()) {
    say(fmt::format("search: {} pieces, as the last attempt found ({} do not pass)",
                    flags.settled_pieces, c.at("pattern.pieces").get<int>()));
    Config fewer = c;
    fewer.values["pattern"]["pieces"] = flags.settled_pieces;
    return search_count(fewer, flags, nullptr);
  }
  if (!fs::exists(out.shell()))
    throw InputError(fmt::format("{} is missing: run `sherd prepare` first", out.shell().string()));
  TriMesh shell = read_mesh(out.shell());
  Bvh bvh = build_bvh(shell);
  check_reach(c, flags, shell, bvh);
  std::optional<Bvh> core;
  Vec3 core_size{0, 0, 0};  // the core's bounding box, mm
  if (fs::exists(out.mesh_dir() / "core_surface.stl")) {
    TriMesh core_mesh = read_mesh(out.mesh_dir() / "core_surface.stl");
    core_size = bounding_box(core_mesh).size();
    core = build_bvh(core_mesh);
  }
  SearchOptions opt = search_options(c);
  opt.core = core ? &*core : nullptr;
  opt.rejected = flags.rejected_candidates;
  opt.known = known;
  opt.check_first = passed;  // the descent's pattern that passed: checked first, not lost
  opt.metrics.require_magnets =
      opt.metrics.require_magnets && core;     // no core, no magnets (see plan)
  opt.metrics.allow_empty = faces_mouth(out);  // a sector over an open mouth has nothing to cut
  // A count whose first 60 candidates have no piece half as wide as the size rule is
  // hopeless: the other candidates are not tried (the widest narrowest piece of 500 was at
  // most 1.24 times that of their first 60 over 30 searches of real scans; man: 18 mm).
  opt.give_up_below = opt.metrics.min_size_across / 2;
  PatternFactory factory = candidate_factory(c, c.at("pattern.pieces").get<int>());
  say(fmt::format("search: {} candidates of {} pieces on {} triangles", opt.candidates,
                  c.at("pattern.pieces").get<int>(), shell.triangles.size()));
  SearchResult r = search_patterns(factory, shell, bvh, opt);
  if (r.gave_up)
    say(
        fmt::format("search: the first {} candidates have no piece wider than {:g} mm, half of "
                    "search.min_size_across: the other {} are not tried",
                    r.candidates.size(), opt.give_up_below,
                    opt.candidates - static_cast<int>(r.candidates.size())));

  fs::path dir = out.root / "search";
  fs::create_directories(dir);
  write_text_atomic(dir / "candidates.json", candidates_json(r, opt).dump(1) + "\n");
  write_text_atomic(dir / "candidates.csv", candidates_csv(r));
  ContactSheetOptions sheet;
  sheet.title = fmt::format("{}: best of {} candidates", c.name(), r.candidates.size());
  write_text_atomic(dir / "contact_sheet.svg", contact_sheet(r, factory, sheet));

  int passing = 0;
  std::map<std::string, int> reasons;
  for (const auto& cand : r.candidates) {
    if (cand.metrics.pass) ++passing;
    for (const auto& why : cand.metrics.reasons)
      ++reasons[why.substr(why.find(':') == std::string::npos ? 0 : why.find(':') + 2)];
  }
  say(fmt::format("search: {} candidates in {:.1f} s: {} pass ({})", r.candidates.size(), r.seconds,
                  passing, cost(r)));
  for (int k = 0; k < std::min<int>(5, static_cast<int>(r.ranking.size())); ++k) {
    const Candidate& cand =
        r.candidates[static_cast<std::size_t>(r.ranking[static_cast<std::size_t>(k)])];
    say(fmt::format(
        "search:   #{} seed {} rotation {} score {:.3f}, narrowest piece {:.1f} mm, area cv "
        "{:.2f}{}",
        k + 1, cand.seed, cand.rotation_index, cand.metrics.score, cand.metrics.min_size_across,
        cand.metrics.area_cv, cand.metrics.pass ? "" : " (rejected)"));
  }
  for (const auto& note : r.verify_notes) say("search: " + note);
  say(fmt::format("search: {}", (dir / "contact_sheet.svg").string()));
  if (r.chosen < 0) {
    check_size_rule(c, flags, shell, bvh, opt, r, core_size);
    // The two commonest reasons, and what would work: the most pieces that pass.
    std::vector<std::pair<int, std::string>> common;
    for (const auto& [why, n] : reasons) common.emplace_back(n, why);
    std::sort(common.rbegin(), common.rend());
    std::string why;
    for (std::size_t k = 0; k < common.size() && k < 2; ++k)
      why += fmt::format("{}{} x {}", k ? "; " : "", common[k].first, common[k].second);
    const int pieces = c.at("pattern.pieces").get<int>();
    Descent seen;
    const int fits = most_pieces_that_pass(c, flags, shell, bvh, opt, pieces, r, &seen);
    say(
        fmt::format("search: fewer pieces: {} searches (counts {}), {} candidates estimated, {} "
                    "checked exactly, {:.1f} s",
                    seen.tried.size(), fmt::join(seen.tried, ", "), seen.estimated, seen.checked,
                    seen.seconds));
    for (const auto& note : r.verify_notes) {
      seen.locks += locks_onto_core(note);
      seen.magnets += lacks_magnet_room(note);
      seen.add_too_large(note);
      ++seen.checked;
    }
    if (c.at("search.fewer_pieces").get<bool>() && fits >= std::min(pieces, 3)) {
      say(fmt::format(
          "search: warning: no pattern of {} pieces passes; {} pieces do, so the puzzle has {} "
          "(search.fewer_pieces = false stops instead)",
          pieces, fits, fits));
      Config fewer = c;
      fewer.values["pattern"]["pieces"] = fits;
      fewer.values["search"]["fewer_pieces"] = false;
      return search_count(fewer, flags, &seen.found, seen.chosen);
    }
    const std::string& commonest = common.empty() ? std::string() : common.front().second;
    // Too small: at 4 pieces or more (the fewest tried) every piece is narrower than
    // min_size_across, so only 2 or 3 could be, and those have no room on the core O sees
    // or lock onto it. Sizes scale with mesh.height (and the core faster: the shell keeps
    // its thickness), but not in proportion (O and the core change), so the height at
    // which the best narrowest piece of that count would be 30 % wider than the rule is
    // named (man at 300 mm: 43 mm at 4 pieces; 400 mm (10 %) fails, 450 mm gives 5 pieces).
    const double need = opt.metrics.min_size_across;
    const Descent::Count* four = nullptr;
    for (const auto& k : seen.counts)
      if (k.pieces >= 4 && (!four || k.pieces < four->pieces)) four = &k;
    const bool too_small =
        need > 0 && four && four->estimated == 0 && four->narrowest > 0 && four->narrowest < need;
    const double height = mesh_height(c);
    const double taller =
        too_small ? 10 * std::ceil(height * 1.3 * need / four->narrowest / 10) : height;
    Remedy remedy;      // what the build may prepare at instead
    std::string cause;  // for the build's log when it does
    std::string fix;
    const PrintOptions print = print_options(c);
    if (fits > 0) {
      fix = fmt::format("{} pieces pass: use --pieces {}", fits, fits);
    } else if (seen.too_large > 0 && seen.too_large >= seen.locks + seen.magnets) {
      // Taller makes it worse, and fewer pieces are larger: the verdict stands (short: a long
      // line is cut).
      // At the height "auto" starts at (not grown for the size rule), a lower one may fit:
      // sizes scale with the height, so the best piece's misfit says how much lower, less 3 %
      // (O and the core move), in whole 10 mm.
      Remedy lower;
      if (flags.max_height > 0 && height <= kAutoHeight) {
        const double misfit = best_misfit(seen.least_too_large.second, print);
        if (misfit > 1) {
          lower.height = 10 * std::floor(height / misfit * 0.97 / 10);
          lower.lower = true;
        }
      }
      throw NoCountPasses(
          fmt::format("search: at {:g} mm tall{} every pattern wide enough has a piece too large "
                      "for the {:g} x {:g} x {:g} mm print.bed (at best {} lying its best way): "
                      "set print.bed to your printer's, or a smaller search.min_size_across",
                      height,
                      height > kAutoHeight && flags.max_height > 0
                          ? fmt::format(" (grown for {:g} mm pieces)", opt.metrics.min_size_across)
                          : "",
                      print.bed.x, print.bed.y, print.bed.z, seen.least_too_large.second),
          lower, "its pieces are larger than print.bed");
    } else if (too_small && taller <= 3000) {
      check_bed_when_grown(c, flags, shell, bvh, opt, four->pieces, four->narrowest, height,
                           grown_height(flags, taller));
      const bool moved = centre_moved(c);
      remedy = Remedy{taller, moved, false};
      cause = fmt::format("the shape is too small for {:g} mm pieces", need);
      fix = fmt::format(
          "no count of pieces passes: at {:g} mm tall the shape is too small: at {} pieces the "
          "widest narrowest piece is {:.0f} mm (need {:g}) and no fewer pass; try {}",
          height, four->pieces, four->narrowest, need, taller_flag(taller, moved, flags));
    } else if (seen.locks > 0 && seen.locks >= seen.magnets && core_not_around_o(c)) {
      // The core was kept whole (O outside it): a lower core.max_slope changes nothing.
      remedy = Remedy{0, false, c.at("mesh.centre") != "interior"};
      cause = "the core is not around O, so pieces lock onto it";
      // The cause and the fix first: a long line is cut (at ~190 characters with a long path).
      fix =
          "no count of pieces passes: O lies outside the core, so pieces wrap around it; try "
          "--centre interior (O at the interior point farthest from the surface)";
    } else if (seen.locks > 0 && seen.locks >= seen.magnets) {
      fix = fmt::format(
          "no count of pieces passes: a piece wraps around part of the core and cannot be "
          "pulled off it; {}",
          c.at("core.star_shaped").get<bool>()
              ? fmt::format("try core.max_slope below {:g} degrees (a smaller core that "
                            "pieces slide off)",
                            c.at("core.max_slope").get<double>())
              : std::string("try core.star_shaped = true (a core cut to what O sees)"));
    } else if (commonest.find("separate parts") != std::string::npos ||
               commonest.find("loose chip") != std::string::npos) {
      fix =
          "no count of pieces passes: sectors from one centre O cut this shape's limbs into "
          "separate parts; try another mesh.centre [x, y, z], or search.require_one_component = "
          "false";
    } else if (commonest.find("magnets") != std::string::npos || seen.magnets > 0) {
      fix = magnet_room_fix(c, flags, r, core_size, seen.fewest, &remedy);
      cause = "the core O sees has no room for magnets";
    } else {
      fix = "no count of pieces passes: relax search.min_size_across";
    }
    const Candidate& best = r.candidates[static_cast<std::size_t>(r.ranking.front())];
    // The cause and the fix first: a long line is cut at its end.
    const std::string none = "no count of pieces passes: ";
    if (fix.rfind(none, 0) == 0)
      throw NoCountPasses(
          fmt::format("search: {} (none of {} candidates of {} pieces passed; at best the "
                      "narrowest piece is {:.0f} mm across; {})",
                      fix, r.candidates.size(), pieces, best.metrics.min_size_across, why),
          remedy, cause);
    throw ConfigError(fmt::format(
        "search: none of {} candidates of {} pieces passed; {} (at best the narrowest piece "
        "is {:.0f} mm across; {})",
        r.candidates.size(), pieces, fix, best.metrics.min_size_across, why));
  }
  const Candidate& best = r.candidates[static_cast<std::size_t>(r.chosen)];
  say(
      fmt::format("search: chosen seed {} rotation [{:.3f}, {:.3f}, {:.3f}], exact score {:.3f}, "
                  "narrowest piece {:.1f} mm",
                  best.seed, best.euler_degrees.x, best.euler_degrees.y, best.euler_degrees.z,
                  r.chosen_exact.score, r.chosen_exact.min_size_across));
  // Reproducible: the resolved configuration records the choice.
  if (fs::exists(out.config())) {
    std::ifstream in(out.config());
    json resolved = json::parse(in);
    resolved["pattern"]["seed"] = best.seed;
    resolved["pattern"]["pieces"] = c.at("pattern.pieces");
    resolved["pattern"]["rotation"] = {best.euler_degrees.x, best.euler_degrees.y,
                                       best.euler_degrees.z};
    write_text_atomic(out.config(), resolved.dump(2) + "\n");
  }
  return r.chosen_pattern;
}

}  // namespace

Pattern run_search(const Config& c, const RunFlags& flags) {
  return search_count(c, flags, nullptr);
}

}  // namespace sherd
