#pragma once

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "sherd/base/vec3.h"
#include "sherd/fracture/spherical_polygon.h"
#include "sherd/mesh/measure.h"
#include "sherd/mesh/mesh.h"

namespace sherd {

//! What a piece should be: its file and the sector it must lie in.
struct PieceSpec {
  std::string name;
  std::filesystem::path stl;
  std::vector<Vec3> outline;   //!< fragment outline, CCW unit vectors
  bool holds_material = true;  //!< the plan expects material in this sector
  double removed_volume =
      0;  //!< mm³ the piece lacks by design (magnet holes), added back in the volume sum
  //! Other sectors it may reach into: those of the loose parts it received (pattern.adopt).
  std::vector<std::vector<Vec3>> also_in = {};
};

//! What verify measured on one piece.
struct PieceCheck {
  std::string name;
  bool present = false;
  std::size_t triangles = 0;
  std::size_t components = 0;
  bool closed = false, oriented = false;
  double volume = 0;  //!< mm³
  Box box;
  double max_outside = 0;  //!< largest distance (mm) of a vertex outside its sector
  std::vector<double>
      part_volumes;  //!< mm³ of each part, largest first, when the piece has several
  std::vector<std::string> problems;  //!< one line each; empty when the piece passes
  bool ok() const { return problems.empty(); }
};

//! The quality gates of a printed piece: what makes it usable in a child's
//! hands (one part, big enough) and on the core (its magnets).
struct PieceGates {
  bool printed = true;         //!< false for a base piece fused to the core: no gates
  bool needs_magnets = false;  //!< the puzzle has a core and magnets, and this is not a base piece
  int k_min = 1;               //!< magnets.k_min
  double min_size_across = 50.8;  //!< mm (paper: 50.8 for ages 6 to 8)
  double max_elongation = 2;      //!< search.max_elongation: longer is a sliver
};

//! A piece's shape measured on its STL (measure_piece_stl); infinite / 0: not measured.
struct PieceShape {
  double size_across = INFINITY;  //!< mm, the projected hull's narrowest caliper
  double width = INFINITY;  //!< mm, across its narrowest direction (ragged: the disc it holds)
  double elongation = 0;    //!< its fragment's diameter / that of a cap of its area
};

//! Parts of a piece smaller than this (mm³) are specks, not loose chips: a
//! boolean's slivers where a cut grazes the surface, or a bit of a claw the
//! size of a rice grain (50 mm³). Render drops them from the STLs (the volume
//! sum then misses them, well within its tolerance); a chip a child could
//! hold, and lose, fails.
inline constexpr double kSpeckVolume = 50.0;

//! What the gates find wrong with a piece, one line each: in several parts
//! (with their volumes), narrower than min_size_across, a sliver (narrower than
//! it across its narrowest part, or longer than max_elongation), fewer than
//! k_min magnet holes found in the STL.
std::vector<std::string> gate_problems(const PieceCheck& check, const PieceShape& shape,
                                       int magnets_found, const PieceGates& gates);

//! The whole puzzle's verdict.
struct VerifyReport {
  std::vector<PieceCheck> pieces;
  double shell_volume = 0, pieces_volume = 0;
  double relative_volume_error = 0;
  bool volume_checked = false;        //!< false with a kerf (volumes then do not add up)
  std::vector<std::string> problems;  //!< puzzle-wide problems
  bool ok() const;
};

struct VerifyOptions {
  double sector_tolerance = 0.01;   //!< mm
  double volume_tolerance = 0.001;  //!< relative
  bool check_volume_sum = true;     //!< off when a kerf removes material
};

//! Distance (mm) by which point p lies outside the cone from O over the
//! outline; 0 inside. `locator` answers point-in-polygon for the same outline.
double distance_outside_sector(const std::vector<Vec3>& outline, const PolygonLocator& locator,
                               const Vec3& p);

//! Checks one STL against its spec.
PieceCheck check_piece(const PieceSpec& spec, const VerifyOptions& opt);

//! Checks a piece already read from spec.stl against its spec.
PieceCheck check_piece_mesh(const PieceSpec& spec, const TriMesh& mesh, const VerifyOptions& opt);

//! Checks every piece and that their volumes add up to the shell's.
VerifyReport verify_pieces(const std::vector<PieceSpec>& pieces, double shell_volume,
                           const VerifyOptions& opt);

//! The verdict from a check per piece (checks[i] of pieces[i]): flags pieces
//! that came back empty and adds the volumes up.
VerifyReport sum_up(const std::vector<PieceSpec>& pieces, std::vector<PieceCheck> checks,
                    double shell_volume, const VerifyOptions& opt);

//! Per-piece and total figures, for manifest.json.
nlohmann::json report_to_json(const VerifyReport& report);

}  // namespace sherd
