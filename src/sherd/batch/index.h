#pragma once

#include <nlohmann/json.hpp>

#include "sherd/batch/collection.h"

namespace sherd {

//! The table of a collection: per puzzle its status ("ok", "failed", "interrupted",
//! "running", "pending"), one-line reason, time, host, the gates from its manifest.json
//! (pieces, size across, magnets), every STL's checksum and the links to its files;
//! with a summary (counts, the span from the first start to the last finish).
nlohmann::json collection_index(const Collection& c);

//! The index as a page: a thumbnail of each puzzle's pattern.svg and links to its
//! assembly sheet, viewer, print plan, manifest and log where they exist.
std::string index_html(const nlohmann::json& index);

//! Writes ROOT/index.json and ROOT/index.html; returns the index.
nlohmann::json write_index(const Collection& c);

}  // namespace sherd
