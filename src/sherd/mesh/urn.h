#pragma once

#include <cstddef>
#include <filesystem>
#include <nlohmann/json_fwd.hpp>
#include <string>
#include <vector>

#include "sherd/mesh/mesh.h"

namespace sherd {

//! A shallow horizontal groove cut into the outer wall.
struct UrnGroove {
  double height = 0;  //!< centre height, mm
  double width = 3;   //!< mm
  double depth = 1;   //!< mm, radial
};

//! A wavy groove whose centre height follows height + amplitude * sin(count * angle).
struct UrnWave {
  double height = 0;
  double amplitude = 10;
  int count = 6;  //!< waves around the pot
  double width = 4;
  double depth = 1;
};

//! A wheel-thrown pot: the outer profile as (radius, height) points from the
//! foot (height 0) to the rim, a constant wall thickness and decoration.
struct UrnProfile {
  std::string name = "urn";
  double wall_thickness = 10;  //!< mm, also the floor thickness
  std::vector<std::pair<double, double>>
      outer;  //!< (radius, height) in mm, heights strictly increasing
  std::vector<UrnGroove> grooves;
  std::vector<UrnWave> waves;
  //! Height of the rim (the last profile point).
  double height() const { return outer.empty() ? 0 : outer.back().second; }
};

//! Parses a profile; `where` (a file name) prefixes error messages. Throws ConfigError.
UrnProfile urn_profile_from_json(const nlohmann::json& j, const std::string& where);
//! Reads a profile JSON file (see examples/saltdean-urn/profile.json). Throws
//! InputError/ConfigError.
UrnProfile read_urn_profile(const std::filesystem::path& path);

//! The urn as a closed, outward-oriented solid of revolution with an open
//! mouth: outer wall with grooves, rim top, inner wall (the outer profile
//! offset inward by the wall thickness), floor and base. The triangle count is
//! within a few per cent of `target_triangles` (at least about 200).
//! Which surface make_urn builds: the closed thick-walled solid, or only the
//! base and outer wall as a scan sees them (open at the rim, the mouth).
enum class UrnSurface { Solid, Outer };

//! Throws GeometryError when the profile curves too tightly for the wall.
TriMesh make_urn(const UrnProfile& profile, std::size_t target_triangles,
                 UrnSurface surface = UrnSurface::Solid);

//! Volume of the ideal urn (smooth profile, exact circles) by fine numerical
//! integration, mm³; what make_urn converges to.
double urn_volume(const UrnProfile& profile);

}  // namespace sherd
