#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "sherd/fracture/pattern.h"
#include "sherd/mesh/mesh.h"
#include "sherd/puzzle/base.h"
#include "sherd/puzzle/handover.h"
#include "sherd/puzzle/magnets.h"
#include "sherd/puzzle/sector.h"

namespace sherd {

//! One piece to cut: its fragment, its sector, and whether the sector holds material.
struct PlannedPiece {
  std::string name;  //!< piece_01 ...
  int index = 0;     //!< fragment index in the pattern
  std::vector<Vec3> outline;
  SectorGeometry sector;
  bool holds_material = true;  //!< some ray from O inside the fragment hits the shell
  int rays = 0, rays_hit = 0;  //!< the sampling behind holds_material
  bool base = false;           //!< a fixed base piece: no magnets, glued or fused to the core
  MagnetPlacement magnets;     //!< where its blind holes go
  std::vector<TriMesh>
      engraving;                //!< the engraved number's solids (Engraving::solids); empty = none
  Vec3 engraving_centre;        //!< where the number sits on the inner face
  double engraving_radius = 0;  //!< every engraving vertex lies within this of its centre
};

//! Every piece of the puzzle, in the frame where O is the origin.
struct Plan {
  std::string pattern_kind;
  std::uint64_t seed = 0;
  double r_near = 0, r_far = 0, kerf = 0;
  double artefact_radius = 0;  //!< largest distance from O to the shell
  Vec3 suggested_centre;       //!< interior point farthest from the surface, in the O frame
  std::vector<PlannedPiece> pieces;
  //! Loose parts given to a neighbour (pattern.adopt), found on the rendered pieces.
  std::vector<Handover> handovers;
};

//! A point or direction as a JSON array [x, y, z], and back (plan.json, core_layout.json).
inline nlohmann::json vec_json(const Vec3& v) { return nlohmann::json::array({v.x, v.y, v.z}); }
inline Vec3 json_vec(const nlohmann::json& j) {
  return {j.at(0).get<double>(), j.at(1).get<double>(), j.at(2).get<double>()};
}

//! How the pieces are cut and finished (sector.*, base.*, magnets.*, finish.* of the
//! configuration).
struct PlanOptions {
  double kerf = 0;               //!< gap between neighbouring pieces, mm
  std::optional<double> r_near;  //!< sectors' near radius, mm; none = just inside the material at O
  std::optional<double>
      r_far;  //!< sectors' far radius, mm; none = one that clears every sector's caps
  double cap_edge_deg = 45;  //!< longest cap edge, degrees (SectorOptions::max_cap_edge_deg)
  BaseOptions base;          //!< the fixed base pieces
  bool magnets = true;       //!< magnet holes (only when there is a core to meet them)
  MagnetOptions magnet;      //!< their sizes and rules
  //! A file of magnet directions or points to use instead of placing them
  //! (read_magnet_points, read only when magnets are cut); empty = placed.
  std::string magnet_points_file;
  bool engrave = true;  //!< the piece number cut into the inner face
};

//! Sectors for every fragment of `pattern`, sized to `shell`, with the empty-sector check.
//! `core` is the core's outer surface when the scan was solidified, else null.
Plan make_plan(const PlanOptions& options, const TriMesh& shell, const Pattern& pattern,
               const TriMesh* core);

nlohmann::json plan_to_json(const Plan& plan);
//! Reads plan.json written by plan_to_json; `source` names the file in errors.
Plan plan_from_json(const nlohmann::json& j, const std::string& source);

}  // namespace sherd
