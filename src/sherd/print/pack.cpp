#include "sherd/print/pack.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "sherd/base/errors.h"

namespace sherd {
namespace {

bool fits(double w, double d, const Bed& bed, double margin) {
  return w <= bed.x - 2 * margin && d <= bed.y - 2 * margin;
}

}  // namespace

std::string fit_problem(const PackItem& item, const Bed& bed, double margin) {
  if (item.height <= bed.z &&
      (fits(item.width, item.depth, bed, margin) || fits(item.depth, item.width, bed, margin)))
    return "";
  return fmt::format(
      "{} is {:.0f} × {:.0f} × {:.0f} mm in its flattest orientation, larger than the bed "
      "{:.0f} × {:.0f} × {:.0f} mm less {:.0f} mm margins (print.bed, print.margin): use a larger "
      "bed, more pieces (pattern.pieces) or more core sections (core.sections)",
      item.name, item.width, item.depth, item.height, bed.x, bed.y, bed.z, margin);
}

std::vector<Placement> shelf_pack(const std::vector<PackItem>& items, const Bed& bed,
                                  double margin) {
  for (const PackItem& it : items)
    if (std::string p = fit_problem(it, bed, margin); !p.empty()) throw GeometryError(p);
  std::vector<std::size_t> order(items.size());
  std::iota(order.begin(), order.end(), 0);
  // Deepest first: each shelf is as deep as its first part.
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return std::min(items[a].width, items[a].depth) > std::min(items[b].width, items[b].depth);
  });
  // First fit: every part goes on the first shelf of the first plate with room
  // for it (either way round), else on a new shelf, else on a new plate.
  struct Shelf {
    double y, depth, x;  // x: where the next part would start
  };
  std::vector<std::vector<Shelf>> plates;
  std::vector<Placement> out(items.size());
  const double right = bed.x - margin, top = bed.y - margin;
  for (std::size_t i : order) {
    const PackItem& it = items[i];
    bool placed = false;
    for (std::size_t pl = 0; pl < plates.size() && !placed; ++pl) {
      for (Shelf& sh : plates[pl]) {
        for (bool turned : {false, true}) {
          const double w = turned ? it.depth : it.width, d = turned ? it.width : it.depth;
          if (d <= sh.depth && sh.x + w <= right) {
            out[i] = {static_cast<int>(pl), sh.x, sh.y, turned};
            sh.x += w + margin;
            placed = true;
            break;
          }
        }
        if (placed) break;
      }
      if (placed) break;
      const double y =
          plates[pl].empty() ? margin : plates[pl].back().y + plates[pl].back().depth + margin;
      const bool turned = !fits(it.width, it.depth, bed, margin);
      const double w = turned ? it.depth : it.width, d = turned ? it.width : it.depth;
      if (y + d <= top && margin + w <= right) {
        plates[pl].push_back({y, d, margin + w + margin});
        out[i] = {static_cast<int>(pl), margin, y, turned};
        placed = true;
      }
    }
    if (!placed) {
      const bool turned = !fits(it.width, it.depth, bed, margin);
      const double w = turned ? it.depth : it.width, d = turned ? it.width : it.depth;
      plates.push_back({{margin, d, margin + w + margin}});
      out[i] = {static_cast<int>(plates.size() - 1), margin, margin, turned};
    }
  }
  return out;
}

}  // namespace sherd
