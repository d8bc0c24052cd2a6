#pragma once

#include <string>
#include <vector>

#include "sherd/mesh/bed_fit.h"

namespace sherd {

//! One part to place: its footprint after orientation, and its height.
struct PackItem {
  std::string name;
  double width = 0, depth = 0, height = 0;
};

//! Where a part lies on which plate: the corner of its footprint, mm.
struct Placement {
  int plate = 0;        //!< 0-based
  double x = 0, y = 0;  //!< the footprint's minimum corner on the bed
  bool turned = false;  //!< footprint turned by 90° to fit
};

//! Shelf packing, first fit: items by decreasing depth; each goes on the
//! first shelf (a row along X) of the first plate with room for it either way
//! round, else on a new shelf, else on a new plate; `margin` between parts and
//! from the bed's edges. Throws GeometryError naming the first part that does
//! not fit an empty bed.
std::vector<Placement> shelf_pack(const std::vector<PackItem>& items, const Bed& bed,
                                  double margin);

//! "piece_03 is 260 × 40 × 30 mm lying down, larger than the bed ..." or "" when it fits.
std::string fit_problem(const PackItem& item, const Bed& bed, double margin);

}  // namespace sherd
