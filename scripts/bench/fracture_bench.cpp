// Speed of the hierarchical fractal fracture (paper: "a few milliseconds").
#include <benchmark/benchmark.h>

#include <cstdint>

#include "sherd/fracture/hierarchical.h"

namespace {

// Paper Fig. 10 settings: m 6, n 6, R 0.3, A 0.1, rho 0.5, sigma 0, r 4.
void hierarchical(benchmark::State& state) {
  sherd::HierarchicalOptions opt;
  opt.pieces = static_cast<int>(state.range(0));
  std::uint64_t seed = 1;
  for (auto _ : state) {
    // A different seed each iteration, cycling, so the median covers many patterns.
    benchmark::DoNotOptimize(sherd::hierarchical_pattern(opt, seed));
    seed = seed % 50 + 1;
  }
}
BENCHMARK(hierarchical)->Arg(16)->Arg(100)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
