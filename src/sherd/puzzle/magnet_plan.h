#pragma once

#include <nlohmann/json.hpp>
#include <vector>

#include "sherd/mesh/raycast.h"
#include "sherd/puzzle/magnets.h"

namespace sherd {

//! Magnets of every piece of a puzzle, in pattern order.
struct MagnetPlan {
  std::vector<MagnetPlacement>
      pieces;             //!< one per fragment; empty for base pieces and empty sectors
  std::vector<int> base;  //!< base fragment indices (pick_base_pieces)
};

//! Places magnets on every fragment that holds material and is not a base
//! piece; with `points` (read_magnet_points) the given points instead (every
//! rejected point named in its piece's problems).
MagnetPlan plan_magnets(const std::vector<std::vector<Vec3>>& outlines,
                        const std::vector<bool>& holds_material, const std::vector<int>& base,
                        const Bvh& shell, const Bvh* core, const MagnetOptions& opt, double kerf,
                        const std::vector<Vec3>* points = nullptr);

//! Every piece hole and every core hole of the plan.
std::vector<HoleCylinder> piece_holes(const MagnetPlacement& p, const MagnetOptions& opt);
std::vector<HoleCylinder> core_holes(const MagnetPlan& plan, const MagnetOptions& opt);

//! Exact JSON round trip (plan.json / manifest): magnets, planned, inner_area, problems.
nlohmann::json placement_to_json(const MagnetPlacement& p);
//! Reads what placement_to_json wrote; `source` names the file in errors (InputError).
MagnetPlacement placement_from_json(const nlohmann::json& j, const std::string& source);

}  // namespace sherd
