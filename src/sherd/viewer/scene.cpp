#include "sherd/viewer/scene.h"

#include <algorithm>

#include "sherd/shell/lod.h"

namespace sherd {

std::size_t simplify_for_display(ViewerScene& scene, std::size_t max_triangles) {
  std::size_t total = 0;
  for (const ViewerPart& p : scene.parts) total += p.mesh.triangles.size();
  std::size_t kept = 0;
  for (ViewerPart& p : scene.parts) {
    const std::size_t n = p.mesh.triangles.size();
    if (n == 0) continue;
    // A tenth of a millimetre is below what a screen shows of a 300 mm artefact.
    TriMesh m = simplify_within(p.mesh, 0.1);
    if (total > max_triangles) {
      const auto share = static_cast<std::size_t>(
          static_cast<double>(max_triangles) * static_cast<double>(n) / static_cast<double>(total));
      if (m.triangles.size() > share) m = simplify(m, std::max<std::size_t>(share, 64));
    }
    if (!m.triangles.empty() && m.triangles.size() <= n) p.mesh = std::move(m);
    kept += p.mesh.triangles.size();
  }
  return kept;
}

}  // namespace sherd
