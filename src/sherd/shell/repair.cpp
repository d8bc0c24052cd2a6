#include "sherd/shell/repair.h"

#include <fmt/format.h>

#include <algorithm>
#include <numeric>
#include <unordered_map>
#include <unordered_set>

#include "sherd/base/cancel.h"
#include "sherd/base/errors.h"
#include "sherd/mesh/measure.h"
#include "sherd/mesh/raycast.h"
#include "sherd/mesh/weld.h"
#include "sherd/shell/shell.h"

namespace sherd {
namespace {

using Tri = std::array<std::uint32_t, 3>;

std::uint64_t edge_key(std::uint32_t a, std::uint32_t b) {
  return (static_cast<std::uint64_t>(std::min(a, b)) << 32) | std::max(a, b);
}

// The triangles around each undirected edge: the sides (3 t + k: side k of
// triangle t, from corner k to k + 1) sorted by edge, then by side, so the
// triangles of an edge are in ascending order. Side s's edge is the run
// [run_begin[s], run_end[s]) of `sides`. Sorting, not hashing: a scan has millions.
struct EdgeTriangles {
  std::vector<std::uint32_t> sides, run_begin, run_end;
  std::size_t overused = 0;  // edges of more than two triangles

  explicit EdgeTriangles(const std::vector<Tri>& tris) {
    std::vector<std::pair<std::uint64_t, std::uint32_t>> keyed(3 * tris.size());
    for (std::uint32_t t = 0; t < tris.size(); ++t)
      for (std::uint32_t k = 0; k < 3; ++k)
        keyed[3 * t + k] = {edge_key(tris[t][k], tris[t][(k + 1) % 3]), 3 * t + k};
    std::sort(keyed.begin(), keyed.end());
    sides.resize(keyed.size());
    run_begin.resize(keyed.size());
    run_end.resize(keyed.size());
    for (std::size_t i = 0; i < keyed.size();) {
      std::size_t j = i;
      while (j < keyed.size() && keyed[j].first == keyed[i].first) ++j;
      overused += j - i > 2;
      for (std::size_t r = i; r < j; ++r) {
        sides[r] = keyed[r].second;
        run_begin[keyed[r].second] = static_cast<std::uint32_t>(i);
        run_end[keyed[r].second] = static_cast<std::uint32_t>(j);
      }
      i = j;
    }
  }
};

// Whether triangle t traverses a->b.
bool traverses(const Tri& t, std::uint32_t a, std::uint32_t b) {
  for (int k = 0; k < 3; ++k)
    if (t[k] == a && t[(k + 1) % 3] == b) return true;
  return false;
}

void flip(Tri& t) { std::swap(t[1], t[2]); }

double area(const TriMesh& m, const Tri& t) {
  return 0.5 *
         norm(cross(m.vertices[t[1]] - m.vertices[t[0]], m.vertices[t[2]] - m.vertices[t[0]]));
}

// Keeps the first of the triangles on the same three vertices.
void drop_duplicates(TriMesh& m, ScanReport& r) {
  std::vector<std::pair<Tri, std::uint32_t>> corners(m.triangles.size());
  for (std::uint32_t t = 0; t < m.triangles.size(); ++t) {
    if (area(m, m.triangles[t]) == 0) ++r.zero_area_triangles;
    Tri s = m.triangles[t];
    std::sort(s.begin(), s.end());
    corners[t] = {s, t};
  }
  std::sort(corners.begin(), corners.end());
  std::vector<char> duplicate(m.triangles.size(), 0);
  for (std::size_t i = 1; i < corners.size(); ++i)
    if (corners[i].first == corners[i - 1].first) duplicate[corners[i].second] = 1;
  std::vector<Tri> kept;
  kept.reserve(m.triangles.size());
  for (std::uint32_t t = 0; t < m.triangles.size(); ++t)
    if (duplicate[t])
      ++r.duplicate_triangles;
    else
      kept.push_back(m.triangles[t]);
  m.triangles = std::move(kept);
}

// Keeps triangles in order while each of their edges has fewer than two kept uses.
void drop_non_manifold(TriMesh& m, ScanReport& r) {
  r.non_manifold_edges += EdgeTriangles(m.triangles).overused;
  if (r.non_manifold_edges == 0) return;
  std::unordered_map<std::uint64_t, int> uses;
  std::vector<Tri> kept;
  for (const Tri& t : m.triangles) {
    bool ok = true;
    for (int k = 0; k < 3; ++k) ok = ok && uses[edge_key(t[k], t[(k + 1) % 3])] < 2;
    if (!ok) {
      ++r.non_manifold_dropped;
      continue;
    }
    for (int k = 0; k < 3; ++k) ++uses[edge_key(t[k], t[(k + 1) % 3])];
    kept.push_back(t);
  }
  m.triangles = std::move(kept);
}

// Breadth-first orientation; returns the component label of each triangle.
std::vector<std::uint32_t> orient(TriMesh& m, ScanReport& r, std::size_t& count) {
  const EdgeTriangles edges(m.triangles);
  std::vector<std::uint32_t> label(m.triangles.size(), UINT32_MAX);
  std::vector<char> flipped(m.triangles.size(), 0);
  count = 0;
  for (std::uint32_t seed = 0; seed < m.triangles.size(); ++seed) {
    if (label[seed] != UINT32_MAX) continue;
    std::vector<std::uint32_t> queue{seed};
    label[seed] = static_cast<std::uint32_t>(count);
    for (std::size_t q = 0; q < queue.size(); ++q) {
      Tri t = m.triangles[queue[q]];
      for (std::uint32_t k = 0; k < 3; ++k) {
        std::uint32_t a = t[k], b = t[(k + 1) % 3];
        // Side k of a triangle flipped here was its side 2 - k when `edges` was built.
        const std::uint32_t side = 3 * queue[q] + (flipped[queue[q]] ? 2 - k : k);
        for (std::uint32_t i = edges.run_begin[side]; i < edges.run_end[side]; ++i) {
          const std::uint32_t n = edges.sides[i] / 3;
          if (n == queue[q]) continue;
          bool agrees = traverses(m.triangles[n], b, a);
          if (label[n] == UINT32_MAX) {
            if (!agrees) flip(m.triangles[n]), flipped[n] = 1;
            label[n] = static_cast<std::uint32_t>(count);
            queue.push_back(n);
          } else if (!agrees && n > queue[q]) {
            ++r.orientation_conflicts;
          }
        }
      }
    }
    ++count;
  }
  return label;
}

// Fills a loop (boundary order) with a fan around its centroid.
void fill(TriMesh& m, const std::vector<std::uint32_t>& loop) {
  Vec3 c;
  for (std::uint32_t v : loop) c += m.vertices[v];
  auto centre = static_cast<std::uint32_t>(m.vertices.size());
  m.vertices.push_back(c / static_cast<double>(loop.size()));
  for (std::size_t i = 0; i < loop.size(); ++i)
    m.triangles.push_back({loop[(i + 1) % loop.size()], loop[i], centre});
}

// A boundary loop that passes a vertex twice (two holes touching at a vertex)
// as simple loops: a fan over the whole would give that vertex's spoke four
// triangles, a non-manifold edge.
std::vector<std::vector<std::uint32_t>> simple_loops(const std::vector<std::uint32_t>& loop) {
  std::vector<std::vector<std::uint32_t>> out;
  std::vector<std::uint32_t> stack;
  std::unordered_map<std::uint32_t, std::size_t> at;  // vertex -> its position on the stack
  for (std::uint32_t v : loop) {
    if (auto it = at.find(v); it != at.end()) {
      std::vector<std::uint32_t> sub(stack.begin() + static_cast<std::ptrdiff_t>(it->second),
                                     stack.end());
      for (std::size_t k = 1; k < sub.size(); ++k) at.erase(sub[k]);
      stack.resize(it->second + 1);
      if (sub.size() >= 3) out.push_back(std::move(sub));
    } else {
      at[v] = stack.size();
      stack.push_back(v);
    }
  }
  if (stack.size() >= 3) out.push_back(std::move(stack));
  return out;
}

// A vessel's mouth is a wide rim, close to a plane: its radius is a good
// part of the object's size (the urn's 0.23 of its height, a head scan's
// neck about 0.25). Holes that ran together around a body wander out of any
// plane; a scanner's blind spot on a figurine's side is narrower (0.09).

double loop_length(const TriMesh& m, const std::vector<std::uint32_t>& loop) {
  double len = 0;
  for (std::size_t i = 0; i < loop.size(); ++i)
    len += distance(m.vertices[loop[i]], m.vertices[loop[(i + 1) % loop.size()]]);
  return len;
}

TriMesh compact(const TriMesh& m) {
  TriMesh out;
  std::vector<std::uint32_t> map(m.vertices.size(), UINT32_MAX);
  for (Tri t : m.triangles) {
    for (auto& v : t) {
      if (map[v] == UINT32_MAX) {
        map[v] = static_cast<std::uint32_t>(out.vertices.size());
        out.vertices.push_back(m.vertices[v]);
      }
      v = map[v];
    }
    out.triangles.push_back(t);
  }
  return out;
}

// Whether every part but `largest` (labels per triangle) is a closed surface: no edge of
// theirs is used by one triangle only.
bool every_other_part_closed(const TriMesh& m, const std::vector<std::uint32_t>& label,
                             std::size_t largest) {
  std::unordered_map<std::uint64_t, int> uses;
  for (std::size_t t = 0; t < m.triangles.size(); ++t) {
    if (label[t] == largest) continue;
    const auto& c = m.triangles[t];
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t u = std::min(c[k], c[(k + 1) % 3]), v = std::max(c[k], c[(k + 1) % 3]);
      ++uses[(std::uint64_t{u} << 32) | v];
    }
  }
  return std::all_of(uses.begin(), uses.end(), [](const auto& e) { return e.second >= 2; });
}

}  // namespace

bool mouth_like(const TriMesh& m, const std::vector<std::uint32_t>& loop, double extent) {
  Vec3 c, n;
  for (std::uint32_t v : loop) c += m.vertices[v];
  c = c / static_cast<double>(loop.size());
  for (std::size_t i = 0; i < loop.size(); ++i)
    n += cross(m.vertices[loop[i]] - c, m.vertices[loop[(i + 1) % loop.size()]] - c);
  if (norm(n) == 0) return false;
  n = normalized(n);
  double off = 0, radius = 0;
  for (std::uint32_t v : loop) {
    off = std::max(off, std::abs(dot(m.vertices[v] - c, n)));
    radius = std::max(radius, norm(m.vertices[v] - c));
  }
  return off <= 0.3 * radius && radius >= 0.12 * extent;
}

TriMesh repair_scan(const TriMesh& scan, const RepairOptions& opt, ScanReport* report) {
  ScanReport local;
  ScanReport& r = report ? *report : local;
  r = {};
  r.triangles_in = scan.triangles.size();
  WeldStats ws;
  TriMesh m = weld(scan, &ws);
  cancel::throw_if_cancelled("prepare");
  r.vertices_merged = ws.vertices_in - ws.vertices_out;
  r.degenerate_triangles = ws.degenerate_dropped;
  drop_duplicates(m, r);
  drop_non_manifold(m, r);
  cancel::throw_if_cancelled("prepare");
  if (m.triangles.empty())
    throw GeometryError("the scan has no usable triangles left after removing degenerate ones");
  std::vector<Tri> before = m.triangles;

  std::size_t parts = 0;
  std::vector<std::uint32_t> label = orient(m, r, parts);
  cancel::throw_if_cancelled("prepare");
  r.components_found = parts;
  std::vector<double> part_area(parts, 0);
  for (std::size_t t = 0; t < m.triangles.size(); ++t)
    part_area[label[t]] += area(m, m.triangles[t]);
  std::size_t largest = std::max_element(part_area.begin(), part_area.end()) - part_area.begin();
  const double total_area = std::accumulate(part_area.begin(), part_area.end(), 0.0);
  if (!opt.keep_all_components && parts > 1 &&
      part_area[largest] < opt.min_largest_share * total_area &&
      every_other_part_closed(m, label, largest)) {
    r.join_parts = true;
    r.notes.push_back(fmt::format(
        "kept all {} parts, closed surfaces (the largest is {:.1f} % of the area): one solid by "
        "their winding number (repair.min_largest_share = 0 keeps the largest alone)",
        parts, 100 * part_area[largest] / total_area));
  } else if (!opt.keep_all_components && parts > 1) {
    std::vector<Tri> kept, kept_before;
    for (std::size_t t = 0; t < m.triangles.size(); ++t)
      if (label[t] == largest) kept.push_back(m.triangles[t]), kept_before.push_back(before[t]);
    m.triangles = std::move(kept);
    before = std::move(kept_before);
    r.notes.push_back(fmt::format(
        "kept the largest of {} parts ({:.1f} % of the area); repair.keep_all_components keeps all",
        parts, 100 * part_area[largest] / total_area));
  } else if (parts > 1) {
    r.notes.push_back(fmt::format("kept all {} parts (repair.keep_all_components)", parts));
  }
  r.components_kept = opt.keep_all_components || r.join_parts ? parts : 1;

  const Vec3 size = bounding_box(m).size();
  const double diagonal = norm(size), extent = std::max({size.x, size.y, size.z});
  std::size_t first_fill = m.triangles.size();
  // One loop may stay open, the mouth: the longest, if it is long. Every
  // other loop is a hole in the scan, however large (a scanner's blind spot
  // under a foot, or two small holes run together), and is filled.
  auto fill_holes = [&](bool count) {
    std::vector<std::vector<std::uint32_t>> loops;
    for (const auto& loop : boundary_loops(m))
      for (auto& simple : simple_loops(loop)) loops.push_back(std::move(simple));
    if (count) r.boundary_loops = loops.size();
    std::size_t mouth = loops.size();
    double longest = opt.max_hole_size * diagonal;
    for (std::size_t i = 0; i < loops.size() && !opt.fill_all_holes; ++i)
      if (double len = loop_length(m, loops[i]); len > longest && mouth_like(m, loops[i], extent))
        longest = len, mouth = i;
    for (std::size_t i = 0; i < loops.size(); ++i) {
      if (i != mouth) {
        fill(m, loops[i]);
        ++r.holes_filled;
      } else if (count) {
        ++r.loops_left_open;
      }
    }
  };
  fill_holes(true);
  // A fan can still meet an edge that two triangles use already (holes that
  // touch along an edge, or an open chain at a pinched vertex): cut those
  // triangles back and fill what opens, for a few rounds.
  for (int round = 0; round < 3; ++round) {
    ScanReport extra;
    drop_non_manifold(m, extra);
    if (extra.non_manifold_edges == 0) break;
    r.non_manifold_dropped += extra.non_manifold_dropped;
    fill_holes(false);
  }
  // Face outward: the volume with the open loops capped must be positive.
  TriMesh capped = m;
  for (const auto& loop : boundary_loops(m)) fill(capped, loop);
  if (signed_volume(capped) < 0) {
    for (auto& t : m.triangles) flip(t);
    r.notes.push_back("the scan faced inward; turned it outward");
  }
  for (std::size_t t = 0; t < before.size(); ++t)
    if (!traverses(m.triangles[t], before[t][0], before[t][1])) ++r.flipped_triangles;
  (void)first_fill;

  m = compact(m);
  r.self_intersections = count_self_intersections(m, opt.intersection_samples, &r.triangles_tested);
  r.triangles_out = m.triangles.size();
  if (r.degenerate_triangles)
    r.notes.push_back(fmt::format("dropped {} degenerate triangles", r.degenerate_triangles));
  if (r.duplicate_triangles)
    r.notes.push_back(fmt::format("dropped {} duplicate triangles", r.duplicate_triangles));
  if (r.non_manifold_edges)
    r.notes.push_back(fmt::format("{} non-manifold edges: dropped {} triangles",
                                  r.non_manifold_edges, r.non_manifold_dropped));
  if (r.flipped_triangles)
    r.notes.push_back(
        fmt::format("turned {} triangles to a consistent orientation", r.flipped_triangles));
  if (r.orientation_conflicts)
    r.notes.push_back(
        fmt::format("{} edges cannot be oriented consistently (a non-orientable part)",
                    r.orientation_conflicts));
  if (r.holes_filled) r.notes.push_back(fmt::format("filled {} holes", r.holes_filled));
  if (r.loops_left_open) r.notes.push_back("left the longest open loop open: the mouth");
  if (r.self_intersections)
    r.notes.push_back(
        fmt::format("{} self-intersecting triangle pairs among {} tested (not fixed; the level set "
                    "tolerates them)",
                    r.self_intersections, r.triangles_tested));
  return m;
}

}  // namespace sherd
