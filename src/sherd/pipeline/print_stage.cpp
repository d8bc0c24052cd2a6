// `sherd print`: the print stage on the configuration's output folder.
#include "sherd/pipeline/options.h"
#include "sherd/pipeline/stage_util.h"
#include "sherd/print/print_plan.h"

namespace sherd {

bool run_print_stage(const Config& c, const RunFlags& flags) {
  PrintOptions opt = print_options(c);
  if (!opt.profile.empty() && std::filesystem::path(opt.profile).is_relative())
    opt.profile = (c.base_dir / opt.profile).lexically_normal().string();
  run_print(c.output(), opt, [&](const std::string& line) { stage::say(flags, line); });
  return true;
}

}  // namespace sherd
