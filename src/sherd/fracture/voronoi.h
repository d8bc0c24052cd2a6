#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "sherd/base/vec3.h"
#include "sherd/fracture/pattern.h"

namespace sherd {

//! Options of the spherical Voronoi fracture pattern (paper section 4.1).
struct VoronoiOptions {
  int cells = 16;                 //!< number of fragments, 2 to 1000
  std::string rotation = "none";  //!< "none" | "random": a uniformly random rotation
  Vec3 rotation_degrees{};        //!< Euler angles (x, then y, then z), applied after "random"
  double min_separation = 1e-4;  //!< radians; a site closer than this to an earlier one is re-drawn
};

//! Voronoi cells of distinct unit-vector sites on the unit sphere, one
//! Fragment per site in input order (site = the input site). Outlines are CCW
//! seen from outside, no edge spans pi or more; neighbours share an edge.
//! Throws GeometryError for fewer than 2 sites or sites Qhull cannot separate.
std::vector<Fragment> spherical_voronoi(const std::vector<Vec3>& sites);

//! A spherical Voronoi pattern of opt.cells uniformly random sites drawn from
//! Rng(seed); identical output for the same options and seed. Throws
//! ConfigError for options out of range.
Pattern voronoi_pattern(const VoronoiOptions& opt, std::uint64_t seed);

}  // namespace sherd
