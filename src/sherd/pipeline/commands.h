#pragma once

#include <cstddef>
#include <filesystem>
#include <string>

namespace sherd {

//! `sherd urn PROFILE -o OUT.stl`: the procedural urn on its own.
struct UrnCommand {
  std::string profile;
  std::string output;
  std::size_t triangles = 60000;
};
//! Writes the urn; returns the process exit code.
int run_urn_command(const UrnCommand& cmd);

//! `sherd config`: every key, its default and meaning.
struct ConfigCommand {
  bool json = false;
};
//! Prints the table (or JSON); returns the process exit code.
int run_config_command(const ConfigCommand& cmd);

//! The error line a user sees: one line, at most 300 characters with its "sherd: error: "
//! prefix (unless the output path alone is nearly that long). A
//! longer message is cut, and written whole to OUT/logs/error.log when the
//! output folder `out` is known (non-empty), which the line then names.
std::string error_line(const std::string& message, const std::filesystem::path& out);

}  // namespace sherd
