// Speed of the search's exact check (issue 12) on a prepared shell (mesh/shell.stl of a build,
// in the puzzle frame: O at the origin): measure_metrics of Voronoi patterns, the print bed's
// gate on, no core. Prints the shell's widest triangle as seen from O and the seconds per check.
//   check_bench SHELL.stl [pieces=5] [checks=5]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numbers>

#include "sherd/fracture/voronoi.h"
#include "sherd/mesh/raycast.h"
#include "sherd/mesh/read_mesh.h"
#include "sherd/search/metrics.h"

int main(int argc, char** argv) {
  using namespace sherd;
  if (argc < 2) {
    std::fprintf(stderr, "usage: check_bench SHELL.stl [pieces=5] [checks=5]\n");
    return 2;
  }
  const int pieces = argc > 2 ? std::atoi(argv[2]) : 5;
  const int checks = argc > 3 ? std::atoi(argv[3]) : 5;
  const TriMesh shell = read_mesh(argv[1]);
  const Bvh bvh = build_bvh(shell);
  MetricOptions opt;
  opt.bed = Bed{};
  const ShellGrid grid = make_shell_grid(shell, bvh, opt.grid, opt.facing_cosine, 2);
  double widest = 0;  // the largest angle between a triangle's centroid and a corner, from O
  for (const auto& t : shell.triangles) {
    const Vec3 c = normalized(shell.vertices[t[0]] + shell.vertices[t[1]] + shell.vertices[t[2]]);
    for (int k = 0; k < 3; ++k)
      widest = std::max(widest,
                        std::acos(std::clamp(dot(c, normalized(shell.vertices[t[k]])), -1.0, 1.0)));
  }
  std::printf("%zu triangles, the widest %.1f degrees from O\n", shell.triangles.size(),
              widest * 180 / std::numbers::pi);
  double total = 0;
  for (int k = 0; k < checks; ++k) {
    VoronoiOptions v;
    v.cells = pieces;
    const Pattern p = voronoi_pattern(v, static_cast<std::uint64_t>(k + 1));
    const auto t0 = std::chrono::steady_clock::now();
    const PuzzleMetrics m = measure_metrics(p, shell, bvh, grid, opt, nullptr, 2);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    total += s;
    std::printf("check %d: %.2f s (%s)\n", k + 1, s,
                m.pass        ? "passes"
                : m.too_large ? "a piece too large"
                              : "fails");
  }
  std::printf("%d pieces: %.2f s per exact check\n", pieces, total / checks);
}
