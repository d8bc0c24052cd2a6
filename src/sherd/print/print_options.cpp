// The profile bundled with sherd.

#include "sherd/print/bundled_profile.h"
#include "sherd/print/print_plan.h"

namespace sherd {
const std::string& bundled_profile() {
  static const std::string text = kBundledProfile;
  return text;
}

}  // namespace sherd
