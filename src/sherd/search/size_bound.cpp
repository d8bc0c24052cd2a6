#include "sherd/search/size_bound.h"

#include <algorithm>
#include <cmath>

namespace sherd {

double height_that_fits(double height, double widest, double need, double margin) {
  if (widest <= 0 || need <= 0) return 0;
  return 10 * std::ceil(height * margin * need / widest / 10 - 1e-9);
}

double size_rule_that_fits(double widest, double margin) {
  return widest > 0 && margin > 0 ? std::floor(widest / margin) : 0;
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
