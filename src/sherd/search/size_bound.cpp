#include "sherd/search/size_bound.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <vector>

namespace sherd {

double height_that_fits(double height, double widest, double need, double margin) {
  if (widest <= 0 || need <= 0) return 0;
  return 10 * std::ceil(height * margin * need / widest / 10 - 1e-9);
}

double size_rule_that_fits(double widest, double margin) {
  return widest > 0 && margin > 0 ? std::floor(widest / margin) : 0;
}

double core_width_for_magnets(double diameter, double edge_margin) {
  return 45 * (diameter + 2 * edge_margin) / (6 + 2 * 4);
}

double height_for_core(double height, double core_width, double need, double inset) {
  if (core_width <= 0 || height <= 0) return 0;
  if (core_width >= need) return height;
  return 10 * std::ceil(height * (need + 2 * inset) / (core_width + 2 * inset) / 10 - 1e-9);
}

std::optional<Shape> next_shape(const Shape& now, const Remedy& r, bool height_auto,
                                double max_height, bool centre_auto) {
  if (r.interior_here && centre_auto && !now.interior) return Shape{now.height, true};
  if (r.lower)
    return height_auto && r.height > 0 && r.height < now.height
               ? std::optional<Shape>(Shape{r.height, now.interior})
               : std::nullopt;
  if (!height_auto || r.height <= now.height) return std::nullopt;
  const double height = r.height <= max_height               ? r.height
                        : r.height <= max_height * kCapSlack ? max_height
                                                             : 0;
  if (height <= now.height) return std::nullopt;
  return Shape{height, now.interior || (r.interior && centre_auto)};
}

double longest_radial_run(const TriMesh& shell, const Bvh& bvh, int samples) {
  std::vector<std::size_t> order(shell.vertices.size());
  std::iota(order.begin(), order.end(), 0);
  const std::size_t half = std::min(order.size(), static_cast<std::size_t>(samples / 2));
  std::partial_sort(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(half), order.end(),
                    [&](std::size_t a, std::size_t b) {
                      return norm(shell.vertices[a]) > norm(shell.vertices[b]);
                    });
  std::vector<std::size_t> rays(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(half));
  const std::size_t rest = order.size() - half;
  const std::size_t stride =
      std::max<std::size_t>(1, rest / std::max(1, samples - static_cast<int>(half)));
  for (std::size_t i = half; i < order.size(); i += stride) rays.push_back(order[i]);
  double longest = 0;
  for (std::size_t i : rays) {
    const Vec3& v = shell.vertices[i];
    if (norm(v) == 0) continue;
    // Entries and exits alternate along the whole line: the hits behind O say whether O is in
    // the material.
    const std::vector<double> hits = line_hits(bvh, Vec3{0, 0, 0}, normalized(v));
    bool inside = false;
    double from = 0;
    for (double t : hits) {
      if (t <= 0) {
        inside = !inside;
        continue;
      }
      if (inside) longest = std::max(longest, t - from);
      inside = !inside;
      from = t;
    }
  }
  return longest;
}

SizeBound size_bound(const PatternFactory& factory, const TriMesh& shell, const Bvh& bvh,
                     SearchOptions o, int pieces, int sample) {
  o.candidates = sample;
  o.verify = 0;  // the estimate only: the question is the size
  o.give_up_below = 0;
  SearchResult r = search_patterns(factory, shell, bvh, o);
  SizeBound b;
  b.pieces = pieces;
  b.sampled = static_cast<int>(r.candidates.size());
  for (const Candidate& c : r.candidates) {
    b.widest = std::max(b.widest, c.metrics.min_size_across);
    b.passing += c.metrics.pass;
  }
  b.too_small = o.metrics.min_size_across > 0 && b.widest < o.metrics.min_size_across;
  b.seconds = r.seconds;
  return b;
}

}  // namespace sherd
