#pragma once

#include <vector>

#include "sherd/fracture/pattern.h"

namespace sherd {

//! The fixed base: pieces that get no magnets (paper: 7 of 16).
//! BaseOptions::count for base.pieces "auto": the paper's 7 of 16, round(7 N / 16) of N.
inline constexpr int kBaseAuto = -1;

struct BaseOptions {
  int count = 0;  //!< base.pieces as a number: the K lowest fragments; kBaseAuto: round(7 N / 16)
  std::vector<int> numbers;   //!< base.pieces as a list of 1-based piece numbers (wins over count)
  bool fuse_to_core = false;  //!< union them into core.scad instead of printing them to glue
};

//! Fragment indices (0-based, ascending) of the base: the given numbers, or the
//! `count` fragments whose sites lie lowest (kBaseAuto: round(7 N / 16) of N) (smallest z; ties by
//! the lowest outline vertex, then index). Throws ConfigError for a count above the number of
//! fragments, or a number out of range or repeated.
std::vector<int> pick_base_pieces(const Pattern& pattern, const BaseOptions& opt);

//! The paper's base for N pieces: 7 of 16, scaled (round(7 N / 16)).
int auto_base_count(int pieces);

//! Whether fragment `index` is in `base` (as pick_base_pieces returns it).
bool is_base_piece(const std::vector<int>& base, int index);

}  // namespace sherd
