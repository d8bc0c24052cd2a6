#include "sherd/search/search.h"

#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <memory>
#include <numeric>
#include <thread>

#include "sherd/base/cancel.h"
#include "sherd/base/errors.h"
#include "sherd/base/rng.h"
#include "sherd/fracture/sphere.h"

namespace sherd {
namespace {

struct UnionFind {
  std::vector<int> parent;
  explicit UnionFind(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
  int find(int x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  }
  void unite(int a, int b) {
    a = find(a), b = find(b);
    if (a != b) parent[std::max(a, b)] = std::min(a, b);
  }
};

// Multi-source breadth-first distance (in grid steps) within equal labels.
std::vector<int> grid_distance(const ShellGrid& g, const std::vector<int>& labels,
                               std::vector<int> queue, int limit) {
  std::vector<int> d(g.dir.size(), -1);
  for (int c : queue) d[c] = 0;
  for (std::size_t h = 0; h < queue.size(); ++h) {
    int c = queue[h];
    if (d[c] >= limit) continue;
    for (int nb : g.neighbours[c])
      if (d[nb] < 0 && labels[nb] == labels[c]) d[nb] = d[c] + 1, queue.push_back(nb);
  }
  return d;
}

// The fast magnet test of one fragment on its deepest grid rays.
// The first (innermost) and last (outermost) of cell c's intervals that the
// piece keeps (kept[i]), or -1 when it keeps none.
int first_kept(const ShellGrid& g, const std::vector<char>& kept, int c) {
  for (int i = g.first[c]; i < g.first[c + 1]; ++i)
    if (kept[i]) return i;
  return -1;
}
int last_kept(const ShellGrid& g, const std::vector<char>& kept, int c) {
  for (int i = g.first[c + 1] - 1; i >= g.first[c]; --i)
    if (kept[i]) return i;
  return -1;
}

void fit_magnets(const std::vector<Vec3>& outline, const std::vector<int>& cells,
                 const std::vector<Vec3>& query, const ShellGrid& g, const std::vector<char>& kept,
                 const MetricOptions& opt, PieceMetrics& p) {
  const MagnetOptions& mo = opt.magnets;
  const double rh = (mo.diameter + mo.diameter_clearance) / 2,
               spacing = mo.diameter + mo.diameter_clearance + 2 * mo.skin;
  std::vector<Vec3> placed;
  bool thick = false;
  p.magnet_margin = -1e9;
  int tested = 0;
  for (int c : cells) {
    const int i = first_kept(g, kept, c);
    if (i < 0 || tested >= 48) continue;
    auto [t0, t1] = g.intervals[i];
    if (t1 - t0 - mo.height - mo.depth_clearance < mo.skin) continue;
    thick = true;
    ++tested;
    Vec3 at = query[c] * t0;
    double margin = distance_to_walls(outline, at) - rh - mo.edge_margin - opt.kerf / 2;
    p.magnet_margin = std::max(p.magnet_margin, margin);
    if (margin < 0) continue;
    if (std::all_of(placed.begin(), placed.end(),
                    [&](const Vec3& q) { return distance(q, at) >= spacing; }))
      placed.push_back(at);
    if (static_cast<int>(placed.size()) >= mo.k_min) break;
  }
  p.magnets_fit = static_cast<int>(placed.size());
  if (!thick) p.magnet_margin = -mo.edge_margin;
}

}  // namespace

PuzzleMetrics grid_metrics(const Pattern& base, const std::vector<int>& labels, const Mat3& q,
                           const ShellGrid& g, const MetricOptions& opt) {
  const int nf = static_cast<int>(base.fragments.size());
  const int cells = static_cast<int>(g.dir.size());
  const Mat3 qt = transpose(q);
  PuzzleMetrics out;
  out.pieces.resize(nf);
  std::vector<Vec3> moment(nf), query(cells);
  std::vector<double> rsum(nf, 0), volume(nf, 0);
  std::vector<int> rcount(nf, 0), boundary;
  std::vector<std::vector<int>> members(nf);
  for (int c = 0; c < cells; ++c) {
    int f = labels[c];
    query[c] = qt * g.dir[c];
    members[f].push_back(c);
    out.pieces[f].outer_area += g.outer_area[c];
    out.pieces[f].inner_area += g.inner_area[c];
    moment[f] += g.outer_moment[c];
    if (g.first[c] < g.first[c + 1]) rsum[f] += g.intervals[g.first[c + 1] - 1].second, ++rcount[f];
    for (int nb : g.neighbours[c])
      if (labels[nb] != f) {
        boundary.push_back(c);
        break;
      }
  }
  std::vector<int> depth = grid_distance(g, labels, boundary, 1 << 30);
  // Spikes: cells within rho of a cell at least rho deep (the opening) are not spikes.
  std::vector<double> cell_mm(nf, 0);
  std::vector<int> rho(nf, 0), core;
  for (int f = 0; f < nf; ++f) {
    double r = rcount[f] ? rsum[f] / rcount[f] : 0;
    cell_mm[f] = g.cell_angle * r;
    rho[f] = cell_mm[f] > 0 ? static_cast<int>(std::lround(opt.spike_width / 2 / cell_mm[f])) : 0;
  }
  for (int c = 0; c < cells; ++c)
    if (depth[c] >= rho[labels[c]]) core.push_back(c);
  std::vector<int> reach = grid_distance(g, labels, core, 1 << 30);
  std::vector<double> spike_area(nf, 0);
  for (int c = 0; c < cells; ++c)
    if (reach[c] < 0 || reach[c] > rho[labels[c]]) spike_area[labels[c]] += g.outer_area[c];
  // Components: radial intervals of neighbouring rays that overlap (with a cell's slack).
  UnionFind uf(g.intervals.size());
  const double omega = g.cell_angle * g.cell_angle;
  for (int c = 0; c < cells; ++c)
    for (int nb : g.neighbours[c]) {
      if (nb <= c || labels[nb] != labels[c]) continue;
      for (int i = g.first[c]; i < g.first[c + 1]; ++i)
        for (int j = g.first[nb]; j < g.first[nb + 1]; ++j) {
          const auto &a = g.intervals[i], &b = g.intervals[j];
          double s = g.cell_angle * std::max(a.second, b.second);
          if (a.first - s <= b.second && b.first - s <= a.second) uf.unite(i, j);
        }
    }
  std::vector<double> part(g.intervals.size(), 0);
  for (int c = 0; c < cells; ++c)
    for (int i = g.first[c]; i < g.first[c + 1]; ++i) {
      const auto& iv = g.intervals[i];
      double v = omega * (iv.second * iv.second * iv.second - iv.first * iv.first * iv.first) / 3;
      part[uf.find(i)] += v;
      volume[labels[c]] += v;
    }
  // Loose parts: the shell is one solid, so every part of a piece but its largest
  // touches a neighbouring piece across a wall (on the grid or not), and render hands
  // it to that neighbour (adopt_loose).
  std::vector<int> main_part(nf, -1);
  if (opt.adopt_loose)
    for (int c = 0; c < cells; ++c)
      for (int i = g.first[c]; i < g.first[c + 1]; ++i) {
        int& m = main_part[labels[c]];
        if (uf.find(i) == i && (m < 0 || part[i] > part[m])) m = i;
      }
  // What each piece keeps: with adopt_loose its largest part only, so that its
  // magnets and size are measured where render leaves them.
  std::vector<char> kept(g.intervals.size(), 1);
  if (opt.adopt_loose)
    for (int c = 0; c < cells; ++c)
      for (int i = g.first[c]; i < g.first[c + 1]; ++i)
        kept[i] = uf.find(i) == main_part[labels[c]];
  for (int c = 0; c < cells; ++c)
    for (int i = g.first[c]; i < g.first[c + 1]; ++i)
      if (uf.find(i) == i) {
        if (opt.adopt_loose && i != main_part[labels[c]]) continue;
        PieceMetrics& p = out.pieces[labels[c]];
        if (part[i] >= opt.min_component_share * volume[labels[c]])
          ++p.components;
        else if (part[i] >= opt.min_chip_volume)  // smaller ones render drops as specks
          ++p.crumbs;
      }

  for (int f = 0; f < nf; ++f) {
    PieceMetrics& p = out.pieces[f];
    const auto& outline = base.fragments[f].outline;
    p.empty = volume[f] <= 0 && p.outer_area + p.inner_area <= 0;
    p.centre = norm(moment[f]) > 0 ? normalized(moment[f]) : q * base.fragments[f].site;
    p.spike_fraction = p.outer_area > 0 ? spike_area[f] / p.outer_area : 0;
    auto& m = members[f];
    std::stable_sort(m.begin(), m.end(), [&](int a, int b) { return depth[a] > depth[b]; });
    double r = rcount[f] ? rsum[f] / rcount[f] : 0;
    for (std::size_t k = 0; k < std::min<std::size_t>(m.size(), 8); ++k)
      p.inscribed_radius =
          std::max(p.inscribed_radius, distance_to_walls(outline, query[m[k]] * r));
    fit_magnets(outline, m, query, g, kept, opt, p);
    // Size across: the piece's rays inside the fragment and along its outline.
    std::vector<Vec3> pts;
    auto add_ray = [&](const Vec3& d, int c) {
      // Only the outermost point of each ray: the projection scales with the
      // distance from O, so nearer points of the ray project inside the hull.
      // A ray of another piece's cell (the outline's) counts only where it is this one's.
      const int i = labels[c] == f ? last_kept(g, kept, c) : g.first[c + 1] - 1;
      if (i >= g.first[c]) pts.push_back(d * g.intervals[i].second);
    };
    // Rays near the outline (two cells deep) and along it; deeper rays lie
    // inside the projected hull unless the surface bulges a lot.
    for (int c : m)
      if (depth[c] <= 2) add_ray(g.dir[c], c);
    for (std::size_t k = 0; k < outline.size(); ++k) {
      Vec3 a = q * outline[k], b = q * outline[(k + 1) % outline.size()];
      int steps = std::max(1, static_cast<int>(std::ceil(arc_length(a, b) / (0.5 * g.cell_angle))));
      for (int s = 0; s < steps; ++s) {
        Vec3 d = normalized(a * (1 - double(s) / steps) + b * (double(s) / steps));
        add_ray(d, g.cell_of(d));
      }
    }
    p.size_across = 0;
    if (pts.size() >= 3) {
      Vec3 c = p.centre;
      const auto [e1, e2] = disc_frame(c);
      std::vector<std::pair<double, double>> xy;
      for (const auto& v : pts) xy.push_back({dot(v, e1), dot(v, e2)});
      const HullExtent e = hull_extent(std::move(xy));
      p.size_across = e.width;
      p.length = e.length;
    }
    p.convex = is_convex_outline(outline);
    p.elongation = fragment_elongation(outline);
  }
  return out;
}

PuzzleMetrics estimate_metrics(const Pattern& base, const PatternLocator& locator,
                               const Mat3& rotation, const ShellGrid& grid,
                               const MetricOptions& opt) {
  const Mat3 qt = transpose(rotation);
  std::vector<int> labels(grid.dir.size());
  int hint = -1;
  for (std::size_t c = 0; c < grid.dir.size(); ++c)
    labels[c] = locator.locate(qt * grid.dir[c], &hint);
  PuzzleMetrics m = grid_metrics(base, labels, rotation, grid, opt);
  judge(m, opt);
  return m;
}

Mat3 candidate_rotation(std::uint64_t seed, int k) {
  if (k == 0) return Mat3{};
  return Rng(seed * 0x9E3779B97F4A7C15ULL ^ (static_cast<std::uint64_t>(k) * 0xD1B54A32D192ED03ULL))
      .rotation();
}

SearchResult search_patterns(const PatternFactory& factory, const TriMesh& shell, const Bvh& bvh,
                             const SearchOptions& o) {
  if (o.candidates < 1)
    throw ConfigError(fmt::format("search.candidates = {}: use at least 1", o.candidates));
  if (o.rotations_per_seed < 1)
    throw ConfigError(
        fmt::format("search.rotations_per_seed = {}: use at least 1", o.rotations_per_seed));
  if (o.threads < 1)
    throw ConfigError(fmt::format("search.threads = {}: use at least 1", o.threads));
  auto t0 = std::chrono::steady_clock::now();
  const int per_seed = o.rotate ? o.rotations_per_seed : 1;
  const int seeds = (o.candidates + per_seed - 1) / per_seed;
  ShellGrid grid = make_shell_grid(shell, bvh, o.metrics.grid, o.metrics.facing_cosine, o.threads);
  SearchResult res;
  auto since = [](std::chrono::steady_clock::time_point t) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
  };
  res.grid_seconds = since(t0);
  auto t1 = std::chrono::steady_clock::now();
  res.candidates.resize(o.candidates);
  // Whether every candidate of seed index s is in o.known, as this search would make it.
  auto known = [&](int s) {
    if (!o.known) return false;
    for (int k = 0; k < per_seed && s * per_seed + k < o.candidates; ++k) {
      const auto i = static_cast<std::size_t>(s * per_seed + k);
      if (i >= o.known->size() ||
          (*o.known)[i].seed != o.first_seed + static_cast<std::uint64_t>(s) ||
          (*o.known)[i].rotation_index != k)
        return false;
    }
    return true;
  };
  std::atomic<int> next{0};
  int last_seed = seeds;  // the seeds evaluated in this phase: [next, last_seed)
  auto work = [&] {
    for (int s = next++; s < last_seed && !cancel::requested(); s = next++) {
      std::uint64_t seed = o.first_seed + static_cast<std::uint64_t>(s);
      if (known(s)) {
        for (int k = 0; k < per_seed && s * per_seed + k < o.candidates; ++k)
          res.candidates[s * per_seed + k] = (*o.known)[s * per_seed + k];
        continue;
      }
      std::string error;
      Pattern base;
      std::unique_ptr<PatternLocator> loc;
      try {
        base = factory(seed);
        loc = std::make_unique<PatternLocator>(base, o.metrics.locator_edge_deg);
      } catch (const std::exception& e) {
        error = e.what();
      }
      for (int k = 0; k < per_seed && s * per_seed + k < o.candidates && !cancel::requested();
           ++k) {
        Candidate& c = res.candidates[s * per_seed + k];
        c.seed = seed;
        c.rotation_index = k;
        c.rotation = candidate_rotation(seed, k);
        c.euler_degrees = euler_degrees(c.rotation);
        c.error = error;
        if (error.empty()) {
          c.metrics = estimate_metrics(base, *loc, c.rotation, grid, o.metrics);
        } else {
          c.metrics.reasons = {"pattern generation failed: " + error};
        }
      }
    }
  };
  auto run = [&] {
    std::vector<std::thread> pool;
    for (int t = 1; t < o.threads; ++t) pool.emplace_back(work);
    work();
    for (auto& t : pool) t.join();
    cancel::throw_if_cancelled("search");
  };
  // Ranks the candidates evaluated so far (pass first, then score; stable: ties keep seed,
  // rotation order) and measures the best exactly, up to `limit` not checked before, until
  // one passes.
  std::vector<char> checked(static_cast<std::size_t>(o.candidates), 0);
  int parts_checks_used = 0;  // over both rounds of a grown search
  int in_a_row = 0;           // the last exact checks that found a piece in parts, in a row
  auto rank_and_check = [&](int limit) {
    auto t = std::chrono::steady_clock::now();
    res.ranking.resize(res.candidates.size());
    std::iota(res.ranking.begin(), res.ranking.end(), 0);
    std::stable_sort(res.ranking.begin(), res.ranking.end(), [&](int a, int b) {
      const Candidate &x = res.candidates[a], &y = res.candidates[b];
      if (x.metrics.pass != y.metrics.pass) return x.metrics.pass;
      return x.metrics.score > y.metrics.score;
    });
    for (std::size_t r = 0; r < res.ranking.size(); ++r)
      res.candidates[res.ranking[r]].rank = static_cast<int>(r) + 1;
    int tried = 0;
    std::vector<int> order = res.ranking;
    if (o.check_first) {
      auto first = std::find_if(order.begin(), order.end(), [&](int i) {
        return res.candidates[i].seed == o.check_first->first &&
               res.candidates[i].rotation_index == o.check_first->second;
      });
      if (first != order.end()) std::rotate(order.begin(), first, first + 1);
    }
    for (int idx : order) {
      const Candidate& c = res.candidates[idx];
      if (!c.metrics.pass || res.parts_stopped) break;
      if (checked[idx] || std::find(o.rejected.begin(), o.rejected.end(),
                                    std::make_pair(c.seed, c.rotation_index)) != o.rejected.end())
        continue;
      if (tried >= limit) break;
      checked[idx] = 1;
      Pattern p = rotated(factory(c.seed), c.rotation);
      ++res.checked;
      PuzzleMetrics exact = measure_metrics(p, shell, bvh, grid, o.metrics, o.core, o.threads);
      if ((exact.parts_only || exact.too_large) && parts_checks_used < o.part_checks)
        ++parts_checks_used;
      else
        ++tried;
      if (exact.pass) {
        res.chosen = idx;
        res.chosen_exact = std::move(exact);
        res.chosen_pattern = std::move(p);
        break;
      }
      if (exact.parts_only) {
        ++res.in_parts;  // summed, not a note each: there can be dozens
        res.parts_stopped = o.parts_in_a_row > 0 && ++in_a_row >= o.parts_in_a_row;
        continue;
      }
      in_a_row = 0;
      res.verify_notes.push_back(
          fmt::format("seed {} rotation {}: passed the estimate, not the exact check: {}", c.seed,
                      c.rotation_index, fmt::join(exact.reasons, "; ")));
    }
    res.verify_seconds += since(t);
  };
  // A sample first when asked: a shape whose best sampled narrowest piece is far below
  // the size rule gives none of the other candidates either. The candidates are the same
  // as in one pass (each depends on its seed and rotation only).
  const int sample_seeds = (o.sample_candidates + per_seed - 1) / per_seed;
  bool decided = false;  // ranked and checked
  if ((o.give_up_below > 0 || o.grow) && sample_seeds < seeds) {
    last_seed = sample_seeds;
    run();
    const int sampled = std::min(o.candidates, sample_seeds * per_seed);
    double widest = 0;
    for (int i = 0; i < sampled; ++i) {
      widest = std::max(widest, res.candidates[i].metrics.min_size_across);
      res.sample_passed += res.candidates[i].metrics.pass;
    }
    if (o.give_up_below > 0 && widest < o.give_up_below) {
      res.candidates.resize(sampled);
      res.gave_up = true;
    } else if (o.grow) {
      res.candidates.resize(sampled);
      rank_and_check(o.verify);
      int unchecked = 0;  // sampled passers neither checked nor rejected
      for (int i = 0; i < sampled; ++i) {
        const Candidate& c = res.candidates[i];
        unchecked += c.metrics.pass && !checked[i] &&
                     std::find(o.rejected.begin(), o.rejected.end(),
                               std::make_pair(c.seed, c.rotation_index)) == o.rejected.end();
      }
      decided = true;
      if (res.chosen < 0 && res.sample_passed > 0 && unchecked == 0 && !res.parts_stopped) {
        res.grown = true;
        res.candidates.resize(o.candidates);
        next = sample_seeds;
        last_seed = seeds;
        run();
        rank_and_check(o.grow_verify);
      }
    } else {
      next = sample_seeds;
    }
  }
  if (!res.gave_up && !decided) {
    last_seed = seeds;
    run();
  }
  if (!decided) rank_and_check(o.verify);
  res.evaluate_seconds = since(t1) - res.verify_seconds;
  res.seconds = since(t0);
  return res;
}

nlohmann::json candidates_json(const SearchResult& r, const SearchOptions& o) {
  using nlohmann::json;
  json cands = json::array();
  for (const auto& c : r.candidates) {
    json j = to_json(c.metrics);
    j["seed"] = c.seed;
    j["rotation_index"] = c.rotation_index;
    j["rotation_degrees"] = {c.euler_degrees.x, c.euler_degrees.y, c.euler_degrees.z};
    j["rank"] = c.rank;
    if (!c.error.empty()) j["error"] = c.error;
    cands.push_back(std::move(j));
  }
  json chosen = nullptr;
  if (r.chosen >= 0) {
    const Candidate& c = r.candidates[r.chosen];
    chosen = {{"seed", c.seed},
              {"rotation_index", c.rotation_index},
              {"rotation_degrees", {c.euler_degrees.x, c.euler_degrees.y, c.euler_degrees.z}},
              {"rank", c.rank},
              {"exact", to_json(r.chosen_exact)}};
  }
  const MetricOptions& m = o.metrics;
  json opts = {
      {"candidates", o.candidates},
      {"first_seed", o.first_seed},
      {"rotate", o.rotate},
      {"rotations_per_seed", o.rotations_per_seed},
      {"verify", o.verify},
      {"min_size_across_mm", m.min_size_across},
      {"require_one_component", m.require_one_component},
      {"adopt_loose", m.adopt_loose},
      {"require_magnets", m.require_magnets},
      {"require_pull_off", m.require_pull_off},
      {"k_min", m.magnets.k_min},
      {"spike_width_mm", m.spike_width},
      {"grid", m.grid},
      {"weights",
       {{"size", m.w_size}, {"balance", m.w_balance}, {"round", m.w_round}, {"spike", m.w_spike}}}};
  return {{"options", opts},
          {"seconds", r.seconds},
          {"chosen", chosen},
          {"verify_notes", r.verify_notes},
          {"candidates", cands}};
}

std::string candidates_csv(const SearchResult& r) {
  std::string s =
      "rank,seed,rotation_index,rx,ry,rz,pass,score,min_size_across_mm,area_cv,min_roundness,"
      "max_spike_fraction,reasons\n";
  for (int idx : r.ranking) {
    const Candidate& c = r.candidates[idx];
    std::string why = fmt::format("{}", fmt::join(c.metrics.reasons, "; "));
    std::replace(why.begin(), why.end(), '"', '\'');
    s += fmt::format("{},{},{},{:.6f},{:.6f},{:.6f},{},{:.4f},{:.2f},{:.4f},{:.3f},{:.3f},\"{}\"\n",
                     c.rank, c.seed, c.rotation_index, c.euler_degrees.x, c.euler_degrees.y,
                     c.euler_degrees.z, c.metrics.pass ? "pass" : "fail", c.metrics.score,
                     c.metrics.min_size_across, c.metrics.area_cv, c.metrics.min_roundness,
                     c.metrics.max_spike_fraction, why);
  }
  return s;
}

}  // namespace sherd
