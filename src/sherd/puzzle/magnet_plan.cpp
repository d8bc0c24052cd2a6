#include "sherd/puzzle/magnet_plan.h"

#include <fmt/format.h>

#include <algorithm>

#include "sherd/base/errors.h"
#include "sherd/base/parallel.h"
#include "sherd/puzzle/base.h"

namespace sherd {

MagnetPlan plan_magnets(const std::vector<std::vector<Vec3>>& outlines,
                        const std::vector<bool>& holds_material, const std::vector<int>& base,
                        const Bvh& shell, const Bvh* core, const MagnetOptions& opt, double kerf,
                        const std::vector<Vec3>* points) {
  MagnetPlan plan;
  plan.base = base;
  if (points) {
    plan.pieces = magnets_from_points(*points, outlines, base, shell, core, opt, kerf);
  } else {
    plan.pieces.resize(outlines.size());
    // Pieces are independent: spread them over the cores; each result has its
    // own slot, so the plan does not depend on the thread count.
    parallel_for(outlines.size(), 0, [&](std::size_t i) {
      const bool holds = i >= holds_material.size() || holds_material[i];
      if (holds && !is_base_piece(base, static_cast<int>(i)))
        plan.pieces[i] = place_magnets(outlines[i], shell, core, opt, kerf);
    });
  }
  return plan;
}

std::vector<HoleCylinder> piece_holes(const MagnetPlacement& p, const MagnetOptions& opt) {
  std::vector<HoleCylinder> out;
  for (const Magnet& m : p.magnets) out.push_back(piece_hole(m, opt));
  return out;
}

std::vector<HoleCylinder> core_holes(const MagnetPlan& plan, const MagnetOptions& opt) {
  std::vector<HoleCylinder> out;
  for (const MagnetPlacement& p : plan.pieces)
    for (const Magnet& m : p.magnets) out.push_back(core_hole(m, opt));
  return out;
}

nlohmann::json placement_to_json(const MagnetPlacement& p) {
  nlohmann::json mags = nlohmann::json::array();
  for (const Magnet& m : p.magnets)
    mags.push_back({{"direction", {m.direction.x, m.direction.y, m.direction.z}},
                    {"axis", {hole_axis(m).x, hole_axis(m).y, hole_axis(m).z}},
                    {"piece_face_r", m.piece_face_r},
                    {"core_face_r", m.core_face_r},
                    {"hole_depth", m.hole_depth},
                    {"hole_diameter", m.hole_diameter},
                    {"core_hole_depth", m.core_hole_depth},
                    {"edge_distance", m.edge_distance},
                    {"skin", m.skin},
                    {"face_unevenness", m.face_unevenness}});
  return {{"planned", p.planned},
          {"inner_area", p.inner_area},
          {"magnets", mags},
          {"problems", p.problems}};
}

MagnetPlacement placement_from_json(const nlohmann::json& j, const std::string& source) {
  try {
    MagnetPlacement p;
    p.planned = j.at("planned").get<int>();
    p.inner_area = j.at("inner_area").get<double>();
    p.problems = j.at("problems").get<std::vector<std::string>>();
    for (const auto& m : j.at("magnets")) {
      Magnet g;
      const auto d = m.at("direction").get<std::vector<double>>();
      if (d.size() != 3)
        throw InputError(fmt::format("{}: magnet direction needs 3 numbers", source));
      g.direction = {d[0], d[1], d[2]};
      if (m.contains("axis")) {  // plans before the holes followed the face normal have none
        const auto a = m.at("axis").get<std::vector<double>>();
        if (a.size() != 3) throw InputError(fmt::format("{}: magnet axis needs 3 numbers", source));
        g.axis = {a[0], a[1], a[2]};
      }
      g.face_unevenness = m.value("face_unevenness", 0.0);
      g.piece_face_r = m.at("piece_face_r").get<double>();
      g.core_face_r = m.at("core_face_r").get<double>();
      g.hole_depth = m.at("hole_depth").get<double>();
      g.hole_diameter = m.at("hole_diameter").get<double>();
      g.core_hole_depth = m.at("core_hole_depth").get<double>();
      g.edge_distance = m.at("edge_distance").get<double>();
      g.skin = m.at("skin").get<double>();
      p.magnets.push_back(g);
    }
    return p;
  } catch (const nlohmann::json::exception& e) {
    throw InputError(
        fmt::format("{}: bad magnets entry ({}); re-run `sherd plan`", source, e.what()));
  }
}

}  // namespace sherd
