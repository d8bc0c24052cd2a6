#include "sherd/pipeline/commands.h"

#include <fmt/format.h>

#include <cstdio>
#include <fstream>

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
    std::printf("%s\n",
                fmt::format("{:<32} {:<10} {}", k.key, k.default_value.dump(), k.doc).c_str());
  return 0;
}

std::string error_line(const std::string& message, const std::filesystem::path& out) {
  // 300 characters in all with the longest prefix main() puts before it, "sherd: internal
  // error: " (23), and the name of the log that holds the whole message.
  constexpr std::size_t kLongest = 300 - 23, kLeast = 120;
  std::string line = message;
  for (char& ch : line)
    if (ch == '\n' || ch == '\r') ch = ' ';
  if (line.size() <= kLongest) return line;
  std::string where;
  if (!out.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(out / "logs", ec);
    std::ofstream log(out / "logs" / "error.log", std::ios::trunc);
    if (log << message << "\n")
      where = " (whole message: " + (out / "logs" / "error.log").string() + ")";
  }
  const std::string dots = " ...";
  std::size_t cut = kLongest > dots.size() + where.size() + kLeast
                        ? kLongest - dots.size() - where.size()
                        : kLeast;  // a very long output path: the line runs over, the cause stays
  while (cut > 0 && (static_cast<unsigned char>(line[cut]) & 0xC0) == 0x80)
    --cut;  // not inside a UTF-8 character
  return line.substr(0, cut) + dots + where;
}

}  // namespace sherd
