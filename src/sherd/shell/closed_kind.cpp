#include "sherd/shell/closed_kind.h"

#include <algorithm>
#include <limits>
#include <vector>

#include "sherd/mesh/measure.h"
#include "sherd/mesh/raycast.h"
#include "sherd/mesh/winding.h"

namespace sherd {
namespace {

// Points of the search grid a side, and rays a candidate before the full count confirms it.
constexpr int kGrid = 11;
constexpr int kProbeRays = 200;
// Candidates at least this share of the deepest found count as deep.
constexpr double kDeepShare = 0.8;

}  // namespace

ClosedKind classify_closed(const TriMesh& mesh, bool search, double min_depth) {
  ClosedKind out;
  if (mesh.triangles.empty()) return out;
  const WindingNumber winding(mesh);
  const Bvh bvh = build_bvh(mesh);
  out.winding = winding(Vec3{});
  if (out.winding < 0.5) {
    out.enclosure = enclosure(bvh, Vec3{});
    if (out.enclosure >= kCavityEnclosure) {
      out.vessel = true;
      return out;
    }
  }
  if (!search) return out;
  const Box box = bounding_box(mesh);
  struct Candidate {
    Vec3 p;
    double depth;
  };
  std::vector<Candidate> found;
  double deepest = 0;
  for (int i = 0; i < kGrid; ++i)
    for (int j = 0; j < kGrid; ++j)
      for (int k = 0; k < kGrid; ++k) {
        const Vec3 f{(i + 0.5) / kGrid, (j + 0.5) / kGrid, (k + 0.5) / kGrid};
        const Vec3 p{box.min.x + f.x * box.size().x, box.min.y + f.y * box.size().y,
                     box.min.z + f.z * box.size().z};
        if (winding(p) >= 0.5) continue;
        const double depth = distance_to_surface(bvh, p);
        if (depth < min_depth || depth < kDeepShare * deepest) continue;
        if (enclosure(bvh, p, kProbeRays) < kMovedCavityEnclosure) continue;
        found.push_back({p, depth});
        deepest = std::max(deepest, depth);
      }
  // Of the cavity's deep points, the one nearest the box centre: O as central as it can be.
  const Vec3 centre = box.centre();
  double nearest = std::numeric_limits<double>::infinity();
  Vec3 best_point;
  double best = -1;
  for (const Candidate& c : found)
    if (c.depth >= kDeepShare * deepest && distance(c.p, centre) < nearest)
      nearest = distance(c.p, centre), best_point = c.p, best = c.depth;
  if (best < 0) return out;
  // Across (+z is up in the frame) to the farthest from the wall: a lathed cavity's axis.
  for (double step = 0.5 * best; step > 0.01 * best; step *= 0.5)
    for (bool better = true; better;) {
      better = false;
      for (int a = 0; a < 2; ++a)
        for (int s = -1; s <= 1; s += 2) {
          Vec3 q = best_point;
          q[a] += s * step;
          const double d = distance_to_surface(bvh, q);
          if (d > best && winding(q) < 0.5 &&
              enclosure(bvh, q, kProbeRays) >= kMovedCavityEnclosure)
            best = d, best_point = q, better = true;
        }
    }
  const double enclosed = enclosure(bvh, best_point);
  if (enclosed < kMovedCavityEnclosure) return out;
  out.vessel = true;
  out.moved = true;
  out.cavity = best_point;
  out.enclosure = enclosed;
  return out;
}

}  // namespace sherd
