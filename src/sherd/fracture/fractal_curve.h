#pragma once

#include <vector>

#include "sherd/base/rng.h"
#include "sherd/base/vec3.h"

namespace sherd {

//! Parameters of the random fractal fracture line (paper Table 1, Algorithm 2).
//! Defaults are the paper's Fig. 10 settings.
struct FractalOptions {
  int m = 6;            //!< m: order of the initial regular polygon on a great circle, 3 to 64
  int n = 6;            //!< n: rounds of edge bisection, 0 to 10 (the curve has m * 2^n vertices)
  double jitter = 0.3;  //!< R: jitter along the curve, in mean adjacent edge lengths, 0 to 0.5
  double amplitude = 0.1;  //!< A: lateral displacement, in mean adjacent edge lengths, 0 to 1
  double decay =
      0.5;  //!< rho: factor on R and A per level, above 0 and at most 1 (1: self-similar)
  double smoothing = 0;  //!< sigma: blend towards a 5-tap Gaussian-smoothed curve, 0 to 1
};

//! Throws ConfigError naming the field (pattern.hierarchical.m, ...) of the
//! first parameter out of its range.
void validate(const FractalOptions& opt);

//! A random closed fractal curve on the unit sphere by random midpoint
//! displacement (paper Algorithm 2): a regular m-gon on a great circle, a
//! uniformly random rotation, then n rounds of perturb-then-bisect and a final
//! perturbation, and optional smoothing. Not necessarily simple. Validates opt.
std::vector<Vec3> random_fractal_polygon(const FractalOptions& opt, Rng& rng);

}  // namespace sherd
