// The print.* keys as PrintOptions, the bundled profile, and file checksums.
#include <fmt/format.h>

#include <algorithm>
#include <cstdint>
#include <fstream>
#include <vector>

#include "sherd/base/errors.h"
#include "sherd/print/bundled_profile.h"
#include "sherd/print/print_plan.h"

namespace sherd {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;

const json* find(const json& tree, const std::string& dotted) {
  const json* node = &tree;
  std::size_t start = 0;
  while (true) {
    auto dot = dotted.find('.', start);
    std::string part = dotted.substr(start, dot - start);
    if (!node->is_object() || !node->contains(part)) return nullptr;
    node = &(*node)[part];
    if (dot == std::string::npos) return node;
    start = dot + 1;
  }
}

double number(const json& c, const std::string& key, double fallback, double lo, double hi) {
  const json* v = find(c, key);
  if (!v) return fallback;
  if (!v->is_number()) throw ConfigError(fmt::format("{} = {} must be a number", key, v->dump()));
  const double x = v->get<double>();
  if (!(x >= lo && x <= hi))
    throw ConfigError(fmt::format("{} = {} is out of range: use {} to {}", key, v->dump(), lo, hi));
  return x;
}

std::string text(const json& c, const std::string& key, const std::string& fallback) {
  const json* v = find(c, key);
  if (!v) return fallback;
  if (!v->is_string()) throw ConfigError(fmt::format("{} = {} must be a string", key, v->dump()));
  return v->get<std::string>();
}

bool flag(const json& c, const std::string& key, bool fallback) {
  const json* v = find(c, key);
  if (!v) return fallback;
  if (!v->is_boolean())
    throw ConfigError(fmt::format("{} = {} must be true or false", key, v->dump()));
  return v->get<bool>();
}
}  // namespace

const std::string& bundled_profile() {
  static const std::string text = kBundledProfile;
  return text;
}

PrintOptions print_options(const json& c) {
  PrintOptions o;
  o.enabled = flag(c, "print.enabled", o.enabled);
  if (const json* bed = find(c, "print.bed")) {
    if (!bed->is_array() || bed->size() != 3 ||
        !std::all_of(bed->begin(), bed->end(),
                     [](const json& x) { return x.is_number() && x.get<double>() > 0; }))
      throw ConfigError(
          fmt::format("print.bed = {} must be [x, y, z] in mm, e.g. [250, 210, 210]", bed->dump()));
    o.bed = {(*bed)[0].get<double>(), (*bed)[1].get<double>(), (*bed)[2].get<double>()};
  }
  o.margin = number(c, "print.margin", o.margin, 0, 100);
  o.overhang_deg = number(c, "print.overhang_deg", o.overhang_deg, 1, 89);
  o.layer_height = number(c, "print.layer_height", o.layer_height, 0.05, 1);
  o.core_layer_height = number(c, "print.core_layer_height", o.core_layer_height, 0.05, 1);
  o.infill = number(c, "print.infill", o.infill, 0, 1);
  o.outer_slack = number(c, "print.outer_slack", o.outer_slack, 0, 10);
  o.slicer = text(c, "print.slicer", o.slicer);
  o.profile = text(c, "print.profile", o.profile);
  o.slice = flag(c, "print.slice", o.slice);
  o.slice_timeout = number(c, "print.slice_timeout", o.slice_timeout, 1, 1e6);
  o.prices.currency = text(c, "print.price.currency", o.prices.currency);
  o.prices.filament_per_kg =
      number(c, "print.price.filament_per_kg", o.prices.filament_per_kg, 0, 1e6);
  o.prices.magnet = number(c, "print.price.magnet", o.prices.magnet, 0, 1e6);
  o.prices.plaster_per_kg =
      number(c, "print.price.plaster_per_kg", o.prices.plaster_per_kg, 0, 1e6);
  o.prices.machine_per_hour =
      number(c, "print.price.machine_per_hour", o.prices.machine_per_hour, 0, 1e6);
  o.magnet_diameter = number(c, "magnets.diameter", o.magnet_diameter, 0, 1e3);
  o.magnet_height = number(c, "magnets.height", o.magnet_height, 0, 1e3);
  o.hole_diameter_clearance =
      number(c, "magnets.diameter_clearance", o.hole_diameter_clearance, 0, 1e3);
  o.hole_depth_clearance = number(c, "magnets.depth_clearance", o.hole_depth_clearance, 0, 1e3);
  return o;
}

}  // namespace sherd
