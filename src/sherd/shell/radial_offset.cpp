// The star core grown by the clearance along its own rays (radial_offset.h): the distance to
// the core is found on each ray by regula falsi, so no level set of the whole core is meshed
// at the voxel and simplified again.
#include "sherd/shell/radial_offset.h"

#include <atomic>
#include <cmath>

#include "sherd/base/parallel.h"
#include "sherd/mesh/measure.h"
#include "sherd/mesh/raycast.h"

namespace sherd {

std::optional<TriMesh> radial_offset(const TriMesh& rays, const TriMesh& core, double distance) {
  if (rays.triangles.empty() || core.triangles.empty() || !(distance > 0)) return std::nullopt;
  const Bvh bvh = build_bvh(core);
  TriMesh out = rays;
  std::atomic<bool> lost{false};
  constexpr double kTolerance = 1e-4;  // mm, on the distance
  constexpr std::size_t kChunk = 1024;
  const std::size_t n = rays.vertices.size();
  parallel_for((n + kChunk - 1) / kChunk, 0, [&](std::size_t chunk) {
    for (std::size_t i = chunk * kChunk; i < std::min(n, (chunk + 1) * kChunk) && !lost; ++i) {
      const Vec3 v = rays.vertices[i];
      const double r = norm(v);
      if (!(r > 0)) {
        lost = true;
        return;
      }
      const Vec3 dir = v / r;
      auto excess = [&](double t) { return distance_to_surface(bvh, dir * t) - distance; };
      // The vertex lies on (or within a fraction of the distance of) the core: below the
      // distance there; outside the core the distance grows along the ray at cos(lean), so
      // the level lies within distance / cos(lean) beyond it. Widen until it is bracketed.
      double lo = r, hi = r + 2 * distance;
      double f_lo = excess(lo), f_hi = excess(hi);
      for (int k = 0; f_hi < 0 && k < 4; ++k)
        lo = hi, f_lo = f_hi, hi += 2 * distance, f_hi = excess(hi);
      if (f_lo >= 0 || f_hi < 0) {
        lost = true;
        return;
      }
      // Regula falsi, Illinois variant: the stale end's value halved.
      double t = lo;
      int side = 0;
      for (int k = 0; k < 60; ++k) {
        t = (lo * f_hi - hi * f_lo) / (f_hi - f_lo);
        const double f = excess(t);
        if (std::abs(f) <= kTolerance || hi - lo <= kTolerance) break;
        if (f < 0) {
          lo = t, f_lo = f;
          if (side == -1) f_hi /= 2;
          side = -1;
        } else {
          hi = t, f_hi = f;
          if (side == 1) f_lo /= 2;
          side = 1;
        }
      }
      out.vertices[i] = dir * t;
    }
  });
  if (lost) return std::nullopt;
  return out;
}

}  // namespace sherd
