#include "sherd/pipeline/commands.h"

#include <cstdio>

#include <fmt/format.h>

#include "sherd/mesh/read_mesh.h"
#include "sherd/mesh/topology.h"
#include "sherd/mesh/urn.h"
#include "sherd/pipeline/config.h"

namespace sherd {

int run_urn_command(const UrnCommand& cmd) {
  TriMesh urn = make_urn(read_urn_profile(cmd.profile), cmd.triangles);
  write_stl(urn, cmd.output);
  std::printf("%s: %s\n", cmd.output.c_str(), analyze(urn).summary().c_str());
  return 0;
}

int run_config_command(const ConfigCommand& cmd) {
  if (cmd.json) {
    std::printf("%s\n", default_config_json().dump(2).c_str());
    return 0;
  }
  for (const auto& k : config_keys())
    std::printf("%s\n", fmt::format("{:<32} {:<10} {}", k.key, k.default_value.dump(), k.doc).c_str());
  return 0;
}

}  // namespace sherd
