#pragma once

// Helpers the render tests share.
#include <filesystem>
#include <string>

#include "sherd/render/engine.h"

namespace sherd::test {

//! EngineRequest without designated initializers (GCC warns about the fields left out).
inline EngineRequest request(const std::string& engine, const std::string& path,
                             const std::filesystem::path& root = {}) {
  EngineRequest r;
  r.engine = engine;
  r.openscad_path = path;
  r.sherd_root = root;
  return r;
}

}  // namespace sherd::test
