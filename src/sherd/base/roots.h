#pragma once

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace sherd {

//! A folder that may hold sherd's scripts/ and node_modules/, and how it was found
//! ("SHERD_ROOT", "found from the program's location", ...).
struct SherdRoot {
  std::filesystem::path dir;
  std::string how;
};

//! Where sherd's folder may be, best first: $SHERD_ROOT (listed whatever it holds, so a
//! caller can say it was wrong), then every folder above the running program for which
//! `holds(folder)` is true (the source tree for a build in it) and share/sherd beside an
//! installed bin/. Found at run time, so no library names the tree it was built in. Both
//! the engine (scripts/openscad-wasm.mjs) and the viewer (node_modules/three) search so.
std::vector<SherdRoot> sherd_roots(const std::function<bool(const std::filesystem::path&)>& holds);

}  // namespace sherd
