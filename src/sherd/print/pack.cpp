#include "sherd/print/pack.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "sherd/base/errors.h"

namespace sherd {
namespace {

struct P2 {
  double x, y;
};

double cross2(const P2& o, const P2& a, const P2& b) {
  return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
}

// Andrew's monotone chain.
std::vector<P2> convex_hull_2d(std::vector<P2> p) {
  std::sort(p.begin(), p.end(),
            [](const P2& a, const P2& b) { return a.x < b.x || (a.x == b.x && a.y < b.y); });
  p.erase(std::unique(p.begin(), p.end(),
                      [](const P2& a, const P2& b) { return a.x == b.x && a.y == b.y; }),
          p.end());
  if (p.size() < 3) return p;
  std::vector<P2> h(2 * p.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && cross2(h[k - 2], h[k - 1], p[i]) <= 0) --k;
    h[k++] = p[i];
  }
  for (std::size_t i = p.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && cross2(h[k - 2], h[k - 1], p[i - 1]) <= 0) --k;
    h[k++] = p[i - 1];
  }
  h.resize(k - 1);
  return h;
}

bool fits(double w, double d, const Bed& bed, double margin) {
  return w <= bed.x - 2 * margin && d <= bed.y - 2 * margin;
}

}  // namespace

Footprint min_area_footprint(const std::vector<Vec3>& points) {
  std::vector<P2> pts;
  pts.reserve(points.size());
  for (const Vec3& v : points) pts.push_back({v.x, v.y});
  std::vector<P2> hull = convex_hull_2d(std::move(pts));
  Footprint best;
  double best_area = 1e300;
  auto try_angle = [&](double a) {
    const double c = std::cos(a), s = std::sin(a);
    double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
    for (const P2& p : hull) {
      const double x = c * p.x - s * p.y, y = s * p.x + c * p.y;
      x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
    }
    if ((x1 - x0) * (y1 - y0) < best_area - 1e-9) {
      best_area = (x1 - x0) * (y1 - y0);
      best = {a, x1 - x0, y1 - y0};
    }
  };
  try_angle(0);
  for (std::size_t i = 0; i < hull.size(); ++i) {
    const P2& a = hull[i];
    const P2& b = hull[(i + 1) % hull.size()];
    try_angle(-std::atan2(b.y - a.y, b.x - a.x));  // this edge along X
  }
  if (best.depth > best.width) {
    best.angle += std::acos(0.0);
    std::swap(best.width, best.depth);
  }
  return best;
}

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
