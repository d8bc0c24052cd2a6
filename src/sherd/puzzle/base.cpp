#include "sherd/puzzle/base.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "sherd/base/errors.h"

namespace sherd {

int auto_base_count(int pieces) { return static_cast<int>(std::lround(7.0 * pieces / 16.0)); }

std::vector<int> pick_base_pieces(const Pattern& pattern, const BaseOptions& opt) {
  const int n = static_cast<int>(pattern.fragments.size());
  std::vector<int> out;
  if (!opt.numbers.empty()) {
    for (int number : opt.numbers) {
      if (number < 1 || number > n)
        throw ConfigError(
            fmt::format("base.pieces lists piece {}; pieces are numbered 1 to {}", number, n));
      if (std::find(out.begin(), out.end(), number - 1) != out.end())
        throw ConfigError(fmt::format("base.pieces lists piece {} twice", number));
      out.push_back(number - 1);
    }
    std::sort(out.begin(), out.end());
    return out;
  }
  const int count = opt.count == kBaseAuto ? auto_base_count(n) : opt.count;
  if (count < 0 || count > n)
    throw ConfigError(
        fmt::format("base.pieces is {}; it must be between 0 and the {} pieces", count, n));
  std::vector<int> order(static_cast<std::size_t>(n));
  std::iota(order.begin(), order.end(), 0);
  auto lowest_vertex = [&](int i) {
    double z = std::numeric_limits<double>::infinity();
    for (const Vec3& v : pattern.fragments[static_cast<std::size_t>(i)].outline)
      z = std::min(z, v.z);
    return z;
  };
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    const double za = pattern.fragments[static_cast<std::size_t>(a)].site.z,
                 zb = pattern.fragments[static_cast<std::size_t>(b)].site.z;
    if (za != zb) return za < zb;
    return lowest_vertex(a) < lowest_vertex(b);
  });
  out.assign(order.begin(), order.begin() + count);
  std::sort(out.begin(), out.end());
  return out;
}

bool is_base_piece(const std::vector<int>& base, int index) {
  return std::binary_search(base.begin(), base.end(), index);
}

}  // namespace sherd
