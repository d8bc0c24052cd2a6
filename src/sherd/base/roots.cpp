#include "sherd/base/roots.h"

#include <cstdlib>
#include <system_error>

namespace sherd {

namespace fs = std::filesystem;

std::vector<SherdRoot> sherd_roots(const std::function<bool(const fs::path&)>& holds) {
  std::vector<SherdRoot> roots;
  if (const char* env = std::getenv("SHERD_ROOT"); env && *env)
    roots.push_back({fs::absolute(env).lexically_normal(), "SHERD_ROOT"});
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec) return roots;
  const std::string how = "found from the program's location";
  for (fs::path d = exe.parent_path(); !d.empty(); d = d.parent_path()) {
    if (holds(d)) roots.push_back({d, how});
    if (holds(d / "share" / "sherd"))
      roots.push_back({d / "share" / "sherd", "sherd's share folder, " + how});
    if (d == d.root_path()) break;
  }
  return roots;
}

}  // namespace sherd
