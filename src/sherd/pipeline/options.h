#pragma once

#include "sherd/pipeline/config.h"
#include "sherd/print/print_plan.h"
#include "sherd/puzzle/magnets.h"
#include "sherd/puzzle/plan.h"
#include "sherd/shell/core_layout.h"

namespace sherd {

//! The stages' typed options, read from the configuration's checked keys.

//! magnets.*, with the core's clearance, spindle and sections they must respect.
MagnetOptions magnet_options(const Config& config);

//! sector.*, base.*, magnets.* and finish.engrave (magnets.points resolved
//! against the configuration's folder).
PlanOptions plan_options(const Config& config);

//! core.*.
CoreOptions core_options(const Config& config);

//! print.*, with the magnet sizes the bill of materials counts.
PrintOptions print_options(const Config& config);

//! Whether verify fails, and the search rejects, a piece that cannot be pulled
//! off the core (verify.pull_off). A preview shell (mesh.preview_triangles) is
//! never printed and its coarse inner face may cross the full core, so there
//! the check only warns.
bool pull_off_required(const Config& config);

}  // namespace sherd
