// Speed of the candidate search (issue 6): 500 candidates of 16 pieces on the
// ~60 k-triangle Saltdean urn, 2 threads. Prints each run and the median, and
// for the chosen candidate how far the grid estimate is from the exact measure.
//   search_bench [runs=3] [candidates=500] [kind=voronoi|hierarchical]
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "sherd/fracture/hierarchical.h"
#include "sherd/fracture/voronoi.h"
#include "sherd/mesh/raycast.h"
#include "sherd/mesh/urn.h"
#include "sherd/search/search.h"

int main(int argc, char** argv) {
  using namespace sherd;
  int runs = argc > 1 ? std::atoi(argv[1]) : 3;
  int candidates = argc > 2 ? std::atoi(argv[2]) : 500;
  std::string kind = argc > 3 ? argv[3] : "voronoi";
  TriMesh urn = make_urn(
      read_urn_profile(std::string(SHERD_SOURCE_DIR) + "/examples/saltdean-urn/profile.json"),
      60000);
  // O at the bounding-box centre, as mesh.centre "auto" does.
  Vec3 lo = urn.vertices[0], hi = lo;
  for (const auto& v : urn.vertices)
    lo = {std::min(lo.x, v.x), std::min(lo.y, v.y), std::min(lo.z, v.z)},
    hi = {std::max(hi.x, v.x), std::max(hi.y, v.y), std::max(hi.z, v.z)};
  Vec3 mid = (lo + hi) * 0.5;
  for (auto& v : urn.vertices) v -= mid;
  Bvh bvh = build_bvh(urn);
  PatternFactory factory = [&](std::uint64_t seed) {
    if (kind == "hierarchical") {
      HierarchicalOptions h;
      h.pieces = 16;
      return hierarchical_pattern(h, seed);
    }
    VoronoiOptions v;
    v.cells = 16;
    return voronoi_pattern(v, seed);
  };
  SearchOptions opt;
  opt.candidates = candidates;
  std::vector<double> t;
  SearchResult r;
  for (int i = 0; i < runs; ++i) {
    r = search_patterns(factory, urn, bvh, opt);
    t.push_back(r.seconds);
    std::printf(
        "run %d: %.2f s (grid %.2f, evaluate %.2f, exact check %.2f; %d candidates, %zu triangles, "
        "%s)\n",
        i + 1, r.seconds, r.grid_seconds, r.evaluate_seconds, r.verify_seconds, candidates,
        urn.triangles.size(), kind.c_str());
  }
  std::sort(t.begin(), t.end());
  int pass = 0;
  for (const auto& c : r.candidates) pass += c.metrics.pass;
  std::printf("median %.2f s; %d of %d candidates pass the estimate\n", t[t.size() / 2], pass,
              candidates);
  for (const auto& n : r.verify_notes) std::printf("  %s\n", n.c_str());
  if (r.chosen < 0) return 0;
  const Candidate& c = r.candidates[r.chosen];
  std::printf("chosen: seed %llu rotation %d, score %.3f (estimate %.3f)\n",
              static_cast<unsigned long long>(c.seed), c.rotation_index, r.chosen_exact.score,
              c.metrics.score);
  double worst_a = 0, worst_s = 0;
  for (std::size_t i = 0; i < c.metrics.pieces.size(); ++i) {
    const auto &e = c.metrics.pieces[i], &x = r.chosen_exact.pieces[i];
    if (x.empty) continue;
    worst_a = std::max(worst_a, std::abs(e.outer_area / x.outer_area - 1));
    worst_s = std::max(worst_s, std::abs(e.size_across / x.size_across - 1));
    std::printf(
        "  piece %2zu: outer area %8.0f mm2 (estimate %+.2f %%), across %6.1f mm (estimate %+.2f "
        "%%), parts %d, spikes %.2f, round %.2f\n",
        i + 1, x.outer_area, 100 * (e.outer_area / x.outer_area - 1), x.size_across,
        100 * (e.size_across / x.size_across - 1), x.components, x.spike_fraction, x.roundness);
  }
  std::printf("largest estimate error on the chosen candidate: area %.2f %%, size across %.2f %%\n",
              100 * worst_a, 100 * worst_s);
}
