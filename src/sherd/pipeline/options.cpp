#include "sherd/pipeline/options.h"

#include "sherd/pipeline/solidify.h"

namespace sherd {

MagnetOptions magnet_options(const Config& c) {
  MagnetOptions o;
  o.diameter = c.at("magnets.diameter").get<double>();
  o.height = c.at("magnets.height").get<double>();
  o.diameter_clearance = c.at("magnets.diameter_clearance").get<double>();
  o.depth_clearance = c.at("magnets.depth_clearance").get<double>();
  o.edge_margin = c.at("magnets.edge_margin").get<double>();
  o.skin = c.at("magnets.skin").get<double>();
  o.k_min = c.at("magnets.k_min").get<int>();
  o.k_max = c.at("magnets.k_max").get<int>();
  o.area_per_magnet = c.at("magnets.area_per_magnet").get<double>();
  o.paper_construction = c.at("magnets.paper_construction").get<bool>();
  o.clearance = c.at("shell.clearance").get<double>();
  o.spindle_diameter = c.at("core.spindle_diameter").get<double>();
  o.sections = c.at("core.sections").get<int>();
  return o;
}

PlanOptions plan_options(const Config& c) {
  PlanOptions o;
  o.kerf = c.at("sector.kerf").get<double>();
  if (c.at("sector.near").is_number()) o.r_near = c.at("sector.near").get<double>();
  if (c.at("sector.far").is_number()) o.r_far = c.at("sector.far").get<double>();
  o.cap_edge_deg = c.at("sector.cap_edge_deg").get<double>();
  const nlohmann::json& base = c.at("base.pieces");
  if (base.is_array())
    o.base.numbers = base.get<std::vector<int>>();
  else if (base.is_number())
    o.base.count = base.get<int>();
  else
    o.base.count = kBaseAuto;
  o.base.fuse_to_core = c.at("base.fuse").get<bool>();
  o.magnets = c.at("magnets.enabled").get<bool>();
  o.magnet = magnet_options(c);
  o.magnet.core_cut = core_mouth_cut(Layout(c.output()));
  const std::string points = c.at("magnets.points").get<std::string>();
  if (!points.empty()) o.magnet_points_file = (c.base_dir / points).string();
  o.engrave = c.at("finish.engrave").get<bool>();
  return o;
}

bool pull_off_required(const Config& c) {
  return c.at("verify.pull_off").get<bool>() &&
         c.at("mesh.preview_triangles").get<std::size_t>() == 0;
}

CoreOptions core_options(const Config& c) {
  CoreOptions core;
  core.spindle_diameter = c.at("core.spindle_diameter").get<double>();
  core.sections = c.at("core.sections").get<int>();
  core.pin_diameter = c.at("core.pin_diameter").get<double>();
  core.pin_length = c.at("core.pin_length").get<double>();
  if (c.at("core.flat_bottom").is_number())
    core.flat_bottom_z = c.at("core.flat_bottom").get<double>();
  core.tiers = c.at("core.tiers").is_number() ? c.at("core.tiers").get<int>() : 0;  // 0: auto
  const nlohmann::json& bed = c.at("print.bed");
  core.bed = {bed[0].get<double>(), bed[1].get<double>(), bed[2].get<double>()};
  core.bed_margin = c.at("print.margin").get<double>();
  return core;
}

PrintOptions print_options(const Config& c) {
  PrintOptions o;
  o.enabled = c.at("print.enabled").get<bool>();
  const nlohmann::json& bed = c.at("print.bed");
  o.bed = {bed[0].get<double>(), bed[1].get<double>(), bed[2].get<double>()};
  o.margin = c.at("print.margin").get<double>();
  o.overhang_deg = c.at("print.overhang_deg").get<double>();
  o.layer_height = c.at("print.layer_height").get<double>();
  o.core_layer_height = c.at("print.core_layer_height").get<double>();
  o.infill = c.at("print.infill").get<double>();
  o.outer_slack = c.at("print.outer_slack").get<double>();
  o.slicer = c.at("print.slicer").get<std::string>();
  o.profile = c.at("print.profile").get<std::string>();
  o.slice = c.at("print.slice").get<bool>();
  o.slice_timeout = c.at("print.slice_timeout").get<double>();
  o.prices.currency = c.at("print.price.currency").get<std::string>();
  o.prices.filament_per_kg = c.at("print.price.filament_per_kg").get<double>();
  o.prices.magnet = c.at("print.price.magnet").get<double>();
  o.prices.plaster_per_kg = c.at("print.price.plaster_per_kg").get<double>();
  o.prices.machine_per_hour = c.at("print.price.machine_per_hour").get<double>();
  o.magnet_diameter = c.at("magnets.diameter").get<double>();
  o.magnet_height = c.at("magnets.height").get<double>();
  o.hole_diameter_clearance = c.at("magnets.diameter_clearance").get<double>();
  o.hole_depth_clearance = c.at("magnets.depth_clearance").get<double>();
  return o;
}

}  // namespace sherd
