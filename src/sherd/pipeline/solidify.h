#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "sherd/mesh/mesh.h"
#include "sherd/pipeline/config.h"
#include "sherd/pipeline/layout.h"
#include "sherd/pipeline/pipeline.h"
#include "sherd/puzzle/magnets.h"

namespace sherd {

//! What solidifying a scan produced, for report.json and the later stages.
struct Solidified {
  std::vector<std::string>
      core_targets;                //!< "core", "core_section_1", ...: scad/X.scad -> stl/X.stl
  double voxel = 0;                //!< level-set voxel used, mm
  double shell_volume = 0;         //!< of the rendered mesh/shell.stl, mm³
  std::vector<std::string> notes;  //!< what the scan repair did
};

//! The part of `scan` that solidify makes the shell of, when its repair keeps only the largest
//! of several parts (repair.keep_all_components false), else nothing: where O must lie (a
//! model of separate parts, such as a spider's body, head and legs, keeps one of them).
std::optional<TriMesh> part_solidified(const Config& config, const TriMesh& scan);

//! Paper step 1 for a raw scan (already in the puzzle frame): repairs it,
//! computes the offset surfaces (mesh/outer, inner, core_surface.stl), writes
//! scad/shell.scad, core.scad and core_section_K.scad, and renders
//! mesh/shell.stl with OpenSCAD, since every piece imports it.
Solidified solidify(const Config& config, const TriMesh& scan, const Layout& out,
                    const RunFlags& flags);

//! The core's inputs from offset surfaces: mesh/core_surface.stl, its layout
//! (mesh/core_layout.json) and scad/shell_lib.scad; the targets to render
//! ("core", "core_section_1", ...).
struct ShellSurfaces;
//! `notes` receives what could not be done as asked (pins without room).
std::vector<std::string> write_core_inputs(const Config& config, const ShellSurfaces& surfaces,
                                           const Layout& out, std::vector<std::string>& notes);

//! The plane the core is cut at, from mesh/core_layout.json: an open vessel's mouth, its normal
//! out of the core; none when the core is not cut there (or not prepared yet).
std::optional<CutPlane> core_mouth_cut(const Layout& out);

//! scad/core.scad and scad/core_section_K.scad, with the core's magnet holes,
//! fused base pieces and guide-line grooves of the plan, and the tier cuts clear of
//! its magnet holes (mesh/core_layout.json); the stems written. `notes` receives a
//! tier cut that could not keep clear.
struct Plan;
std::vector<std::string> write_core_scad(const Config& config, const Layout& out, const Plan& plan,
                                         std::vector<std::string>* notes = nullptr);

//! The engine the configuration asks for (render.engine, render.openscad). The first
//! call given `say` in a run tells it, in one line, which engine and why (or, when it
//! falls back to a slower one, what is missing and the fix).
struct Engine;
struct EngineRequest;
Engine configured_engine(const Config& config,
                         const std::function<void(const std::string&)>& say = {});
//! What render.engine and render.openscad ask for.
EngineRequest engine_request(const Config& config);

}  // namespace sherd
