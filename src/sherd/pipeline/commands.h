#pragma once

#include <cstddef>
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

}  // namespace sherd
