#pragma once

#include <cstdint>

#include "sherd/base/vec3.h"

namespace sherd {

//! A small random number generator whose output is the same on every machine
//! and compiler for a given seed (std distributions are implementation-defined).
//! xoshiro256** seeded through splitmix64.
class Rng {
 public:
  explicit Rng(std::uint64_t seed);

  //! Next 64 random bits.
  std::uint64_t next_u64();
  //! Uniform in [0, 1), 53 bits.
  double uniform();
  //! Uniform in [a, b).
  double uniform(double a, double b) { return a + (b - a) * uniform(); }
  //! Uniform in [-1, 1]: the paper's randSigned().
  double signed_unit() { return uniform(-1.0, 1.0); }
  //! Uniform integer in [0, n), without modulo bias; n > 0.
  std::uint64_t below(std::uint64_t n);
  //! Standard normal deviate (Box-Muller, no cached second value).
  double normal();
  //! Uniformly distributed point on the unit sphere.
  Vec3 unit_vector();
  //! Uniformly distributed rotation in SO(3) (Shoemake's method).
  Mat3 rotation();

 private:
  std::uint64_t s_[4];
};

}  // namespace sherd
