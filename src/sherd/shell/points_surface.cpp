#include "sherd/shell/points_surface.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <unordered_map>
#include <unordered_set>

#include "sherd/mesh/measure.h"
#include "sherd/mesh/topology.h"
#include "sherd/shell/offset.h"
#include "sherd/shell/shell.h"

namespace sherd {
namespace {

struct Bounds {
  Vec3 lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
};

Bounds bounds_of(const std::vector<Vec3>& points) {
  Bounds b;
  for (const Vec3& p : points)
    for (int k = 0; k < 3; ++k) {
      b.lo[k] = std::min(b.lo[k], p[k]);
      b.hi[k] = std::max(b.hi[k], p[k]);
    }
  return b;
}

// Points hashed into cubic cells of side `cell` from `origin`.
class CellGrid {
 public:
  CellGrid(const std::vector<Vec3>& points, Vec3 origin, double cell)
      : points_(points), origin_(origin), cell_(cell) {
    for (std::uint32_t i = 0; i < points.size(); ++i) cells_[key(index(points[i]))].push_back(i);
  }
  std::array<std::int64_t, 3> index(const Vec3& p) const {
    return {static_cast<std::int64_t>(std::floor((p.x - origin_.x) / cell_)),
            static_cast<std::int64_t>(std::floor((p.y - origin_.y) / cell_)),
            static_cast<std::int64_t>(std::floor((p.z - origin_.z) / cell_))};
  }
  static std::uint64_t key(const std::array<std::int64_t, 3>& c) {
    auto u = [](std::int64_t v) { return static_cast<std::uint64_t>(v + (1 << 20)) & 0x1fffff; };
    return u(c[0]) | u(c[1]) << 21 | u(c[2]) << 42;
  }
  // Distance to the nearest point at a positive distance from p (infinity when none within
  // max_rings cells).
  double nearest(const Vec3& p, int max_rings) const {
    const auto c = index(p);
    double best = std::numeric_limits<double>::infinity();
    for (int r = 0; r <= max_rings; ++r) {
      for (std::int64_t i = -r; i <= r; ++i)
        for (std::int64_t j = -r; j <= r; ++j)
          for (std::int64_t k = -r; k <= r; ++k) {
            if (std::max({std::abs(i), std::abs(j), std::abs(k)}) != r) continue;  // the ring only
            auto it = cells_.find(key({c[0] + i, c[1] + j, c[2] + k}));
            if (it == cells_.end()) continue;
            for (std::uint32_t q : it->second) {
              const double d = norm(points_[q] - p);
              if (d > 0) best = std::min(best, d);
            }
          }
      // Every point within r cells of p's cell has been seen.
      if (best <= r * cell_) break;
    }
    return best;
  }

 private:
  const std::vector<Vec3>& points_;
  Vec3 origin_;
  double cell_;
  std::unordered_map<std::uint64_t, std::vector<std::uint32_t>> cells_;
};

// One point per cell of side `cell`: where the balls are much wider than the spacing, the
// points between add nothing to their union but time.
std::vector<Vec3> thinned(const std::vector<Vec3>& points, const Bounds& b, double cell) {
  std::unordered_set<std::uint64_t> seen;
  std::vector<Vec3> out;
  for (const Vec3& p : points) {
    std::array<std::int64_t, 3> c{};
    for (int k = 0; k < 3; ++k)
      c[k] = static_cast<std::int64_t>(std::floor((p[k] - b.lo[k]) / cell));
    if (seen.insert(CellGrid::key(c)).second) out.push_back(p);
  }
  return out;
}

}  // namespace

double point_spacing(const std::vector<Vec3>& points, std::size_t sample) {
  if (points.size() < 2) return 0;
  const Bounds b = bounds_of(points);
  const double diagonal = norm(b.hi - b.lo);
  if (!(diagonal > 0)) return 0;
  // Points on a surface of about diagonal² area lie about diagonal / sqrt(n) apart.
  const double cell = diagonal / std::sqrt(static_cast<double>(points.size()));
  const CellGrid grid(points, b.lo, cell);
  const std::size_t step =
      std::max<std::size_t>(1, points.size() / std::max<std::size_t>(1, sample));
  std::vector<double> d;
  for (std::size_t i = 0; i < points.size(); i += step) {
    const double n = grid.nearest(points[i], 64);
    if (std::isfinite(n)) d.push_back(n);
  }
  if (d.empty()) return 0;
  std::nth_element(d.begin(), d.begin() + static_cast<std::ptrdiff_t>(d.size() / 2), d.end());
  return d[d.size() / 2];
}

PointsSurface surface_from_points(const std::vector<Vec3>& points,
                                  const PointsSurfaceOptions& opt) {
  PointsSurface out;
  out.points = points.size();
  if (points.size() < opt.min_points) {
    out.failure = PointsFailure::TooFew;
    return out;
  }
  out.spacing = point_spacing(points);
  const Bounds b = bounds_of(points);
  const double size = std::max({b.hi.x - b.lo.x, b.hi.y - b.lo.y, b.hi.z - b.lo.z});
  const double max_radius = opt.max_radius > 0 ? opt.max_radius : size / 4;
  // particlesToSdf skips balls narrower than 1.5 voxels.
  double radius = std::max(opt.radius_factor * out.spacing, 2.0 * opt.voxel);
  const bool dense = radius * opt.radius_growth < max_radius;
  // The share of the outer part in what the balls enclose, or 0 when they enclose no cavity of
  // a real share of it (not a pocket between balls): a gap is left open.
  struct Union {
    TriMesh outer;
    double share = 0;
  };
  auto ball_union = [&](double r, double voxel) {
    const double cell = std::max(r / 4, voxel);
    const std::vector<Vec3> balls = cell > out.spacing ? thinned(points, b, cell) : points;
    std::vector<TriMesh> parts = split_components(ball_union_surface(balls, voxel, r));
    double outer_volume = 0, cavity_volume = 0, enclosed = 0;
    std::size_t outer = 0;
    for (std::size_t i = 0; i < parts.size(); ++i) {
      const double v = signed_volume(parts[i]);
      if (v > outer_volume) outer_volume = v, outer = i;
      cavity_volume = std::min(cavity_volume, v);
      if (v > 0) enclosed += v;
    }
    Union u;
    if (outer_volume > 0 && -cavity_volume >= 0.05 * outer_volume) {
      u.share = outer_volume / enclosed;
      u.outer = std::move(parts[outer]);
    }
    return u;
  };
  for (;; radius *= opt.radius_growth) {
    out.radius = radius = std::min(radius, max_radius);
    // Whether balls of this radius close the surface is told on a grid of a quarter of it
    // (fast); the surface is then made at the voxel asked for.
    const double coarse = std::max(opt.voxel, radius / 4);
    if (coarse > opt.voxel && ball_union(radius, coarse).share == 0) {
      if (radius >= max_radius) break;
      continue;
    }
    Union u = ball_union(radius, opt.voxel);
    if (u.share > 0) {
      out.kept_share = u.share;
      if (out.kept_share < 0.5) {
        out.failure = PointsFailure::ManyParts;
        return out;
      }
      // The closed solid grown by `radius`, eroded back by it.
      LevelSetOffsets eroded = level_set_offsets(u.outer, opt.voxel, {radius}, 0);
      out.mesh = largest_part(eroded.surfaces[0]);
      if (out.mesh.triangles.empty()) out.failure = PointsFailure::TooSparse;
      return out;
    }
    if (radius >= max_radius) break;
  }
  out.failure = dense ? PointsFailure::OpenGap : PointsFailure::TooSparse;
  return out;
}

}  // namespace sherd
