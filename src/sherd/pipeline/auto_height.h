#pragma once

#include "sherd/mesh/mesh.h"
#include "sherd/pipeline/config.h"
#include "sherd/pipeline/pipeline.h"

namespace sherd {

// print.bed before the first prepare of `sherd build` (search/bed_height.h): a sample of
// patterns on the artefact's surface says at which heights its pieces fit the bed, in a second,
// before the shell is built and searched (minutes for a wide bowl).

//! The height to prepare at first: mesh_height(c) (mesh.height "auto": 300 mm) when a sampled
//! pattern's pieces fit the bed there, or the build may grow the shape to a height where they may;
//! with mesh.height "auto", a lower one at which they fit and are wide enough. Says why in the
//! log. Throws NoCountPasses when no height fits both (auto). A fixed height is returned as given,
//! unsampled (the search and verify decide). `framed`: the artefact at mesh_height(c), O at the
//! origin.
double height_for_print_bed(const Config& c, const RunFlags& flags, const TriMesh& framed,
                            bool height_auto);

}  // namespace sherd
