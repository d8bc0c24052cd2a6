#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "sherd/base/errors.h"
#include "sherd/pipeline/config.h"
#include "sherd/search/size_bound.h"

namespace sherd {

class WorkerPool;

//! How a stage reports progress to the user (one line at a time).
using Reporter = std::function<void(const std::string&)>;

//! Flags of `sherd render` / `sherd build` that are not part of the puzzle.
struct RunFlags {
  bool force = false;             //!< re-render pieces that are up to date
  bool allow_empty = false;       //!< go on when a sector holds no material
  Reporter report;                //!< progress lines; null = stderr
  WorkerPool* workers = nullptr;  //!< engine workers started ahead (sherd build); null = per render
  //! Search candidates (seed, rotation index) whose rendered pieces failed verify: not chosen
  //! again.
  std::vector<std::pair<std::uint64_t, int>> rejected_candidates;
  //! The piece count an earlier attempt settled on (search.fewer_pieces), 0 = none: a retry
  //! searches that count straight away.
  int settled_pieces = 0;
  //! mesh.height "auto" in `sherd build`: the search's verdicts name heights up to this one as
  //! the build's to try (mesh.max_height); 0: the height is fixed.
  double max_height = 0;
  //! Why the build prepared at this height and centre (mesh.height "auto" grew it, or O moved
  //! for magnet room), for mesh/report.json; "" for the first prepare.
  std::string shape_note;
};

//! The search's verdict that no count of pieces passes at this height and centre, and what
//! would change it; what() is the one line for the user. `sherd build` prepares again at the
//! remedy's height or centre when the configuration lets it (next_shape).
class NoCountPasses : public ConfigError {
 public:
  NoCountPasses(const std::string& what, Remedy remedy, std::string cause)
      : ConfigError(what), remedy_(remedy), cause_(std::move(cause)) {}
  const Remedy& remedy() const { return remedy_; }
  //! The cause in a few words ("the shape is too small for 50.8 mm pieces"), for the log.
  const std::string& cause() const { return cause_; }

 private:
  Remedy remedy_;
  std::string cause_;
};

//! mesh.height as a number: "auto" starts at kAutoHeight.
inline constexpr double kAutoHeight = 300;
double mesh_height(const Config& config);

//! The pattern the configuration asks for, with a fixed seed (not "auto").
struct Pattern;
Pattern make_pattern(const Config& config);

//! `sherd search`: measures many candidate patterns on the shell and ranks them
//! (out/NAME/search/); returns the chosen one, or throws when none passes.
Pattern run_search(const Config& config, const RunFlags& flags);

//! True when O is enclosed by the artefact (mesh/artefact.stl) but for an
//! open mouth: a sector with no material then looks out through the mouth.
struct Layout;
bool faces_mouth(const Layout& out);

//! Stage 1: read, check and frame the artefact; write mesh/*.stl and puzzle.json.
void run_prepare(const Config& config, const RunFlags& flags);
//! Stage 2: the fracture pattern: pattern.json and pattern.svg.
void run_pattern(const Config& config, const RunFlags& flags);
//! Stage 3: sectors per piece, and a check that every sector holds material: plan.json.
void run_plan(const Config& config, const RunFlags& flags);
//! Stage 4: editable OpenSCAD files and the output folder's Makefile.
void run_scad(const Config& config, const RunFlags& flags);
//! Stage 5: render every piece with OpenSCAD; false when a job failed.
bool run_render(const Config& config, const RunFlags& flags);
//! Stage 6: check the STLs and write manifest.json; false when a check failed.
bool run_verify(const Config& config, const RunFlags& flags);
//! After verify (viewer.enabled in build): puzzle.glb (every printed part as a
//! named node) and viewer.html (the 3D viewer and web puzzle, offline).
bool run_viewer_stage(const Config& config, const RunFlags& flags);
//! Stage 7 (optional, print.enabled in build): orient, pack and slice the
//! printed parts; print/ with plates, G-code, print.json and print.html.
bool run_print_stage(const Config& config, const RunFlags& flags);
//! `sherd reprint OUT PIECE`: renders one piece again from the output folder
//! alone, compares it with the STL there, and slices a plate for it in
//! print/reprint_PIECE/.
bool run_reprint(const Config& config, const std::string& piece, const RunFlags& flags);
//! All stages in order; false when rendering or verification failed.
bool run_build(const Config& config, const RunFlags& flags);

}  // namespace sherd
