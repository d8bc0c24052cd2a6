#include "sherd/shell/star_core.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>
#include <queue>
#include <thread>

#include "sherd/mesh/measure.h"
#include "sherd/mesh/raycast.h"

namespace sherd {

std::optional<StarCore> star_shaped_core(const TriMesh& core, double spacing,
                                         double max_slope_deg) {
  if (core.triangles.empty() || !(spacing > 0)) return std::nullopt;
  const Bvh bvh = build_bvh(core);
  const Vec3 o{0, 0, 0};
  if (!is_inside(bvh, o)) return std::nullopt;
  double far = 0;
  for (const Vec3& v : core.vertices) far = std::max(far, norm(v));
  // A cube edge spans a quarter turn: n cells give a spacing of about far * (pi / 2) / n.
  const int n =
      std::clamp(static_cast<int>(std::ceil(far * std::numbers::pi / 2 / spacing)), 8, 320);

  // The cube's surface on the integer lattice {-n, -n + 2, ..., n}^3: points on
  // an edge or a corner are shared by the faces that meet there.
  StarCore out;
  std::map<std::array<int, 3>, std::uint32_t> index;
  std::vector<Vec3> dirs;
  auto vertex = [&](std::array<int, 3> p) {
    auto [it, added] = index.emplace(p, static_cast<std::uint32_t>(dirs.size()));
    if (added) dirs.push_back(normalized(Vec3{double(p[0]), double(p[1]), double(p[2])}));
    return it->second;
  };
  for (int axis = 0; axis < 3; ++axis)
    for (int sign : {-1, 1}) {
      const int u = (axis + 1) % 3, w = (axis + 2) % 3;
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
          auto corner = [&](int a, int b) {
            std::array<int, 3> p{};
            p[axis] = sign * n;
            p[u] = -n + 2 * a;
            p[w] = -n + 2 * b;
            return vertex(p);
          };
          std::uint32_t c00 = corner(i, j), c10 = corner(i + 1, j), c11 = corner(i + 1, j + 1),
                        c01 = corner(i, j + 1);
          // (u, w, axis) is right-handed: counter-clockwise in (u, w) faces +axis.
          if (sign > 0) {
            out.core.triangles.push_back({c00, c10, c11});
            out.core.triangles.push_back({c00, c11, c01});
          } else {
            out.core.triangles.push_back({c00, c11, c10});
            out.core.triangles.push_back({c00, c01, c11});
          }
        }
    }
  out.directions = static_cast<int>(dirs.size());
  // The solid angle each ray stands for: a lattice cell (area 4) at cube point p covers
  // 4 n / |p|^3 steradians; the sum is rescaled to 4 pi for the shared edge and corner points.
  std::vector<double> solid_angle(dirs.size(), 0), hidden(dirs.size(), 0);
  {
    double total = 0;
    for (const auto& [p, k] : index) {
      const double r = std::sqrt(double(p[0]) * p[0] + double(p[1]) * p[1] + double(p[2]) * p[2]);
      solid_angle[k] = 4.0 * n / (r * r * r);
      total += solid_angle[k];
    }
    for (double& w : solid_angle) w *= 4 * std::numbers::pi / total;
  }
  out.core.vertices.resize(dirs.size());
  const double nowhere = std::numeric_limits<double>::infinity();
  std::atomic<bool> lost{false};  // written by every casting thread
  auto cast = [&](std::size_t from, std::size_t to) {
    for (std::size_t k = from; k < to; ++k) {
      // Every hit along the ray from O (inside the core: an exit, then entries and exits
      // alternating), hits closer than 1e-7 merged (a ray through a shared edge).
      std::vector<double> hits;
      for (double h : ray_hits(bvh, o, dirs[k]))
        if (hits.empty() || h - hits.back() > 1e-7) hits.push_back(h);
      double t = hits.empty() ? nowhere : hits.front();
      // A ray through a vertex or along an edge may slip between triangles: nudge it.
      for (int tries = 0; t == nowhere && tries < 6; ++tries) {
        Vec3 nudge{0, 0, 0};
        (tries % 3 == 0 ? nudge.x : tries % 3 == 1 ? nudge.y : nudge.z) = tries < 3 ? 1e-7 : -1e-7;
        t = first_hit(bvh, o, normalized(dirs[k] + nudge));
      }
      if (t == nowhere) lost = true;  // a gap in the core: the caller keeps it as it is
      out.core.vertices[k] = dirs[k] * (t == nowhere ? 0.0 : t);
      // Beyond the first exit the ray enters and leaves the core again where O does not
      // see it: that volume, (t_out^3 - t_in^3) / 3 per steradian, is what the cut removes.
      std::vector<double> beyond;
      for (double h : hits)
        if (h > t + 1e-9) beyond.push_back(h);
      double v = 0;
      for (std::size_t i = 0; i + 1 < beyond.size(); i += 2)
        v += (std::pow(beyond[i + 1], 3) - std::pow(beyond[i], 3)) / 3;
      hidden[k] = v * solid_angle[k];
    }
  };
  const std::size_t threads = std::max(1u, std::min(8u, std::thread::hardware_concurrency()));
  std::vector<std::thread> pool;
  for (std::size_t t = 0; t < threads; ++t)
    pool.emplace_back(cast, dirs.size() * t / threads, dirs.size() * (t + 1) / threads);
  for (auto& th : pool) th.join();
  if (lost) return std::nullopt;
  if (max_slope_deg > 0 && max_slope_deg < 90) {
    // Lower the radial function r(d) until its surface leans at most max_slope_deg from
    // the ray: log r may grow by tan(slope) per radian between neighbouring rays, the
    // least r that allows (a shortest path in log r, by Dijkstra from every ray at once).
    const double k = std::tan(max_slope_deg * std::numbers::pi / 180);
    std::vector<std::vector<std::uint32_t>> next(dirs.size());
    for (const auto& t : out.core.triangles)
      for (int e = 0; e < 3; ++e) next[t[e]].push_back(t[(e + 1) % 3]);
    std::vector<double> logr(dirs.size());
    for (std::size_t i = 0; i < dirs.size(); ++i)
      logr[i] = std::log(std::max(norm(out.core.vertices[i]), 1e-9));
    const std::vector<double> before = logr;
    using Item = std::pair<double, std::uint32_t>;
    std::priority_queue<Item, std::vector<Item>, std::greater<>> queue;
    for (std::uint32_t i = 0; i < dirs.size(); ++i) queue.push({logr[i], i});
    while (!queue.empty()) {
      auto [l, i] = queue.top();
      queue.pop();
      if (l > logr[i]) continue;
      for (std::uint32_t j : next[i]) {
        const double a = std::acos(std::clamp(dot(dirs[i], dirs[j]), -1.0, 1.0));
        if (l + k * a < logr[j]) queue.push({logr[j] = l + k * a, j});
      }
    }
    for (std::size_t i = 0; i < dirs.size(); ++i)
      if (logr[i] < before[i]) {
        const double r0 = std::exp(before[i]), r1 = std::exp(logr[i]);
        out.lowered_volume += (r0 * r0 * r0 - r1 * r1 * r1) / 3 * solid_angle[i];
        out.core.vertices[i] = dirs[i] * r1;
      }
  }
  out.volume = signed_volume(out.core);
  for (double v : hidden) out.hidden_volume += v;
  return out;
}

}  // namespace sherd
