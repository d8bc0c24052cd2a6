#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "sherd/fracture/pattern.h"

namespace sherd {

//! The pattern as JSON: {"kind", "seed", "rotation" (3 rows), "parameters",
//! "fragments": [{"piece", "outline", "site", "neighbours", "area"}]}.
//! Numbers round-trip exactly; "piece" and "area" are informative only.
nlohmann::json pattern_to_json(const Pattern& pattern);

//! Parses pattern_to_json's layout; throws InputError naming source_name and
//! the bad field (e.g. "fragments[3].outline[2]").
Pattern pattern_from_json(const nlohmann::json& json, const std::string& source_name);

//! Writes pattern.json atomically (temporary file, then rename); throws OutputError.
void write_pattern_json(const Pattern& pattern, const std::filesystem::path& path);

//! Reads a file written by write_pattern_json; throws InputError.
Pattern read_pattern_json(const std::filesystem::path& path);

}  // namespace sherd
