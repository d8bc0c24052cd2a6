#pragma once

#include <fmt/format.h>

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "sherd/base/vec3.h"

namespace sherd {

//! One fragment of a fracture pattern: a simple spherical polygon on the unit
//! sphere. Edges are great-circle arcs between consecutive vertices.
struct Fragment {
  //! Unit vectors, counter-clockwise seen from outside the sphere, closed
  //! implicitly (last vertex joins the first), no duplicate vertices.
  std::vector<Vec3> outline;
  //! A unit vector strictly inside the fragment (Voronoi: its centroid).
  Vec3 site;
  //! Indices of fragments that share a boundary arc with this one.
  std::vector<int> neighbours;
};

//! A partition of the unit sphere into fragments, with what made it.
struct Pattern {
  std::string kind;           //!< "voronoi" or "hierarchical"
  std::uint64_t seed = 0;     //!< seed of the Rng that made it
  Mat3 rotation;              //!< rotation applied to the pattern after generation
  nlohmann::json parameters;  //!< generator parameters, as the user gave them
  std::vector<Fragment> fragments;
};

//! The pattern turned by q: every outline vertex and site, and the recorded rotation.
inline Pattern rotated(Pattern p, const Mat3& q) {
  for (auto& f : p.fragments) {
    for (auto& v : f.outline) v = q * v;
    f.site = q * f.site;
  }
  p.rotation = q * p.rotation;
  return p;
}

//! File stem of the piece cut from fragment `index` (0-based) of `count`:
//! "piece_01" ... "piece_16"; three digits from 100 pieces on.
inline std::string piece_name(int index, int count) {
  return fmt::format("piece_{:0{}}", index + 1, count >= 100 ? 3 : 2);
}

}  // namespace sherd
