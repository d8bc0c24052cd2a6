#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <vector>

#include "sherd/base/vec3.h"
#include "sherd/fracture/fractal_curve.h"
#include "sherd/fracture/pattern.h"

namespace sherd {

//! Options of the hierarchical fractal fracture (paper section 4.2, Table 1,
//! Algorithm 1).
struct HierarchicalOptions {
  int pieces = 16;  //!< N: number of fragments, 2 to 1000
  double r = 4;     //!< r: largest area ratio of the halves of a split, above 1
  //! Largest elongation (spherical_elongation) of a split's halves: a split
  //! that cuts a sliver off is drawn again, as one beyond r is; 0: any (the
  //! paper's Algorithm 1, which gives about 19 % slivers with the Fig. 10 preset).
  double max_elongation = 2;
  FractalOptions curve;  //!< the fracture-line generator
  int max_attempts_per_split =
      2000;                 //!< fresh curves tried per split before giving up, 1 to 1000000
  Vec3 rotation_degrees{};  //!< Euler angles (x, then y, then z) applied to the result
};

//! One accepted split of Algorithm 1, in order.
struct SplitRecord {
  int fragment = 0;         //!< index of the split fragment at that time
  double area = 0;          //!< its area (steradians)
  double area_inside = 0;   //!< area of the half inside the curve
  double area_outside = 0;  //!< area of the half outside the curve
  int attempts = 0;         //!< curves drawn for this split, including the accepted one
};

//! Throws ConfigError naming the field (pattern.pieces, pattern.hierarchical.r,
//! ...) of the first option out of range.
void validate(const HierarchicalOptions& opt);

//! Options from a "pattern" JSON object: {"pieces": N, "hierarchical": {"m",
//! "n", "R", "A", "rho", "sigma", "r", "max_attempts_per_split"}}, missing
//! keys at their defaults; throws ConfigError for unknown keys or bad values.
HierarchicalOptions hierarchical_options_from_json(const nlohmann::json& pattern);

//! The options as the JSON object hierarchical_options_from_json reads.
nlohmann::json to_json(const HierarchicalOptions& opt);

//! A hierarchical fractal fracture pattern of opt.pieces fragments from
//! Rng(seed), identical for the same options and seed on every machine.
//! Fragments are simple, counter-clockwise and conforming: every edge is
//! shared, reversed, by exactly one neighbour. From 8 pieces on each fits an
//! open hemisphere: the two sides of the first curve, and the near-lunes they
//! split into, span near-antipodal points, so they are split first.
//! Records each accepted split in *splits if given. Throws ConfigError for
//! options out of range or when no acceptable split is found in time.
Pattern hierarchical_pattern(const HierarchicalOptions& opt, std::uint64_t seed,
                             std::vector<SplitRecord>* splits = nullptr);

}  // namespace sherd
