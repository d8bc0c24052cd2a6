// sherd_shell_bench [triangles] [voxel] [thickness] [simplify_error]: times make_shell_surfaces
// on the urn's outer wall revolved at about `triangles` triangles (default
// 1.3 M). Prints figures; run it under /usr/bin/time -v for the peak memory.
#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <exception>
#include <string>

#include "shell_fixtures.h"
#include "sherd/mesh/urn.h"
#include "sherd/shell/shell.h"

int main(int argc, char** argv) {
  try {
    double triangles = argc > 1 ? std::stod(argv[1]) : 1.3e6;
    sherd::ShellOptions opt;
    if (argc > 2) opt.voxel = std::stod(argv[2]);
    if (argc > 3) opt.thickness = std::stod(argv[3]);
    if (argc > 4) opt.simplify_error = std::stod(argv[4]);
    sherd::UrnProfile profile =
        sherd::read_urn_profile(SHERD_SOURCE_DIR "/examples/saltdean-urn/profile.json");
    // 2 * segments * rows triangles, rows = 13 * subdivide, segments ~ 1.5 * rows.
    int subdivide =
        std::max(1, static_cast<int>(std::lround(std::sqrt(triangles / (2 * 1.5 * 169)))));
    int segments = std::max(16, static_cast<int>(std::lround(triangles / (2.0 * 13 * subdivide))));
    sherd::TriMesh scan = sherd::testing::urn_outer_surface(profile, segments, subdivide);
    auto start = std::chrono::steady_clock::now();
    sherd::ShellSurfaces s = sherd::make_shell_surfaces(scan, opt);
    double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    fmt::print(
        "scan {} triangles, voxel {} mm, t {} mm, simplified within {} mm: outer {} / inner {} / "
        "core {} triangles in {:.2f} s\n",
        scan.triangles.size(), s.voxel, opt.thickness, opt.simplify_error, s.outer.triangles.size(),
        s.inner.triangles.size(), s.core.triangles.size(), seconds);
    return 0;
  } catch (const std::exception& e) {
    fmt::print(stderr, "sherd_shell_bench: {}\n", e.what());
    return 1;
  }
}
