#include "sherd/fracture/voronoi.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <numeric>
#include <sstream>
#include <unordered_map>

#include "sherd/base/errors.h"
#include "sherd/base/rng.h"
#include "sherd/fracture/sphere.h"

// Qhull's reentrant C API (libqhull_r): the C++ wrapper headers of Qhull 2020
// do not compile as C++20. Included last: it defines many macros.
extern "C" {
#include <libqhull_r/qhull_ra.h>
}

namespace sherd {
namespace {

constexpr double kPi = std::numbers::pi;
// Sites this close to one plane make Qhull's hull flat: their cells are lunes.
constexpr double kCoplanarTol = 1e-12;
// Voronoi vertices of adjacent hull facets closer than this (chord) are one
// vertex: 4+ co-circular sites give several facets with one circumcentre.
constexpr double kMergeTol = 1e-11;

Vec3 any_perpendicular(const Vec3& n) {
  const Vec3 axis = std::abs(n.x) < 0.6 ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
  return normalized(cross(n, axis));
}

// Normal of a plane through all sites, or the zero vector if there is none
// (within tol). Two sites always share a plane through the centre.
Vec3 common_plane_normal(const std::vector<Vec3>& sites, double tol) {
  if (sites.size() == 2) {
    const Vec3 n = cross(sites[0], sites[1]);
    return norm(n) > 1e-300 ? normalized(n) : any_perpendicular(sites[0]);
  }
  const Vec3& s0 = sites[0];
  std::size_t i1 = 1;
  for (std::size_t i = 2; i < sites.size(); ++i)
    if (squared_norm(sites[i] - s0) > squared_norm(sites[i1] - s0)) i1 = i;
  Vec3 best{};
  for (std::size_t i = 1; i < sites.size(); ++i) {
    const Vec3 c = cross(sites[i1] - s0, sites[i] - s0);
    if (squared_norm(c) > squared_norm(best)) best = c;
  }
  if (squared_norm(best) == 0) return {};
  const Vec3 n = normalized(best);
  for (const Vec3& s : sites)
    if (std::abs(dot(n, s - s0)) > tol) return {};
  return n;
}

// Sites on one plane with normal n: every cell is a lune between two
// half great circles from n to -n, with a mid-arc vertex on each.
std::vector<Fragment> lune_cells(const std::vector<Vec3>& sites, const Vec3& n) {
  const Vec3 e1 = any_perpendicular(n);
  const Vec3 e2 = cross(n, e1);
  const std::size_t count = sites.size();
  std::vector<double> phi(count);
  for (std::size_t i = 0; i < count; ++i) phi[i] = std::atan2(dot(sites[i], e2), dot(sites[i], e1));
  std::vector<int> order(count);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return phi[a] < phi[b]; });
  auto meridian = [&](double angle) { return e1 * std::cos(angle) + e2 * std::sin(angle); };
  auto bisector = [&](int a, int b) {
    double gap = std::fmod(phi[b] - phi[a] + 4 * kPi, 2 * kPi);
    if (gap == 0) gap = 2 * kPi;
    return phi[a] + gap / 2;
  };
  std::vector<Fragment> cells(count);
  for (std::size_t k = 0; k < count; ++k) {
    const int i = order[k];
    const int prev = order[(k + count - 1) % count];
    const int next = order[(k + 1) % count];
    Fragment& f = cells[i];
    f.site = sites[i];
    f.outline = {n, meridian(bisector(prev, i)), -n, meridian(bisector(i, next))};
    f.neighbours = {prev, next};
    std::sort(f.neighbours.begin(), f.neighbours.end());
    f.neighbours.erase(std::unique(f.neighbours.begin(), f.neighbours.end()), f.neighbours.end());
  }
  return cells;
}

struct HullFacet {
  std::vector<int> sites;       // point ids of the facet's vertices
  std::vector<int> neighbours;  // indices of adjacent facets
  Vec3 normal;                  // outward unit normal = Voronoi vertex
};

struct HullError {
  std::string message;
};

// Convex hull of the sites with Qhull (default options: coplanar facets are
// merged, so 4+ co-circular sites usually give one facet). Throws HullError.
std::vector<HullFacet> convex_hull(const std::vector<Vec3>& sites) {
  std::vector<coordT> coords;
  coords.reserve(3 * sites.size());
  for (const Vec3& s : sites) coords.insert(coords.end(), {s.x, s.y, s.z});
  char* text = nullptr;
  std::size_t text_size = 0;
  FILE* messages = open_memstream(&text, &text_size);
  qhT qh_storage;
  qhT* qh = &qh_storage;
  qh_zero(qh, messages);
  char command[] = "qhull";
  const int status = qh_new_qhull(qh, 3, static_cast<int>(sites.size()), coords.data(), False,
                                  command, nullptr, messages);
  std::vector<HullFacet> facets;
  if (status == 0) {
    std::unordered_map<const facetT*, int> index_of;
    facetT* facet;
    FORALLfacets index_of[facet] = static_cast<int>(index_of.size());
    facets.resize(index_of.size());
    FORALLfacets {
      HullFacet& out = facets[index_of.at(facet)];
      vertexT *vertex, **vertexp;
      FOREACHvertex_(facet->vertices) out.sites.push_back(qh_pointid(qh, vertex->point));
      facetT *neighbor, **neighborp;
      FOREACHneighbor_(facet) out.neighbours.push_back(index_of.at(neighbor));
      out.normal = normalized(Vec3{facet->normal[0], facet->normal[1], facet->normal[2]});
    }
  }
  qh_freeqhull(qh, !qh_ALL);
  int curlong = 0, totlong = 0;
  qh_memfreeshort(qh, &curlong, &totlong);
  std::fclose(messages);
  std::string log = text ? text : "";
  std::free(text);
  if (status != 0) {
    const std::size_t eol = log.find('\n', log.find_first_not_of('\n'));
    throw HullError{log.substr(0, eol)};
  }
  return facets;
}

bool contains(const std::vector<int>& v, int x) {
  return std::find(v.begin(), v.end(), x) != v.end();
}

int find_root(std::vector<int>& parent, int i) {
  while (parent[i] != i) i = parent[i] = parent[parent[i]];
  return i;
}

// The site other than s shared by adjacent facets a and b (their common edge).
int shared_other_site(const HullFacet& a, const HullFacet& b, int s) {
  for (int t : a.sites)
    if (t != s && contains(b.sites, t)) return t;
  return -1;
}

std::vector<Fragment> hull_cells(const std::vector<Vec3>& sites) {
  const std::vector<HullFacet> facets = convex_hull(sites);
  const int count = static_cast<int>(sites.size());
  // Merge Voronoi vertices of adjacent facets that coincide.
  std::vector<int> parent(facets.size());
  std::iota(parent.begin(), parent.end(), 0);
  for (std::size_t i = 0; i < facets.size(); ++i)
    for (int j : facets[i].neighbours)
      if (distance(facets[i].normal, facets[j].normal) < kMergeTol) {
        const int a = find_root(parent, static_cast<int>(i)), b = find_root(parent, j);
        parent[std::max(a, b)] = std::min(a, b);
      }
  std::vector<std::vector<int>> incident(count);
  for (std::size_t i = 0; i < facets.size(); ++i)
    for (int s : facets[i].sites) incident[s].push_back(static_cast<int>(i));

  std::vector<Fragment> cells(count);
  for (int s = 0; s < count; ++s) {
    if (incident[s].size() < 3)
      throw GeometryError(
          fmt::format("Voronoi site {} is not a vertex of the sites' convex hull: "
                      "sites too close together or not on the unit sphere",
                      s));
    // Walk the facets around s through shared edges (hull adjacency).
    std::vector<int> ring{incident[s][0]};
    int prev = -1;
    while (true) {
      const int cur = ring.back();
      int next = -1;
      for (int g : facets[cur].neighbours)
        if (g != prev && contains(facets[g].sites, s) && (g != ring.front() || ring.size() > 2)) {
          next = g;
          break;
        }
      if (next < 0)
        throw GeometryError(
            fmt::format("Voronoi cell {}: hull facets around the site do not close", s));
      if (next == ring.front()) break;
      if (ring.size() > incident[s].size())
        throw GeometryError(
            fmt::format("Voronoi cell {}: hull facets around the site do not close", s));
      prev = cur;
      ring.push_back(next);
    }
    // Orient CCW seen from outside.
    double turn = 0;
    for (std::size_t k = 0; k < ring.size(); ++k)
      turn +=
          dot(sites[s], cross(facets[ring[k]].normal, facets[ring[(k + 1) % ring.size()]].normal));
    if (turn < 0) std::reverse(ring.begin(), ring.end());

    Fragment& f = cells[s];
    f.site = sites[s];
    for (std::size_t k = 0; k < ring.size(); ++k) {
      const int a = ring[k], b = ring[(k + 1) % ring.size()];
      const int ra = find_root(parent, a), rb = find_root(parent, b);
      if (ra == rb) continue;  // zero-length edge: the cells only touch at a point
      f.outline.push_back(facets[rb].normal);
      f.neighbours.push_back(shared_other_site(facets[a], facets[b], s));
    }
    if (f.outline.size() < 3)
      throw GeometryError(
          fmt::format("Voronoi cell {} collapsed to {} vertices", s, f.outline.size()));
    std::sort(f.neighbours.begin(), f.neighbours.end());
    f.neighbours.erase(std::unique(f.neighbours.begin(), f.neighbours.end()), f.neighbours.end());
  }
  return cells;
}

}  // namespace

std::vector<Fragment> spherical_voronoi(const std::vector<Vec3>& sites) {
  if (sites.size() < 2)
    throw GeometryError(
        fmt::format("spherical Voronoi needs at least 2 sites, got {}", sites.size()));
  const Vec3 n = common_plane_normal(sites, kCoplanarTol);
  if (squared_norm(n) > 0) return lune_cells(sites, n);
  try {
    return hull_cells(sites);
  } catch (const HullError& e) {
    const Vec3 flat = common_plane_normal(sites, 1e-8);
    if (squared_norm(flat) > 0) return lune_cells(sites, flat);
    throw GeometryError(
        fmt::format("Qhull failed on {} Voronoi sites: {}", sites.size(), e.message));
  }
}

Pattern voronoi_pattern(const VoronoiOptions& opt, std::uint64_t seed) {
  if (opt.cells < 2 || opt.cells > 1000)
    throw ConfigError(fmt::format("pattern.pieces = {} is out of range: use 2 to 1000", opt.cells));
  if (opt.rotation != "none" && opt.rotation != "random")
    throw ConfigError(fmt::format(
        "pattern.rotation = \"{}\" is unknown: use \"none\" or \"random\"", opt.rotation));
  if (!(opt.min_separation >= 0 && opt.min_separation < 0.1))
    throw ConfigError(fmt::format(
        "pattern.min_separation = {} is out of range: use 0 to 0.1 radians", opt.min_separation));

  Rng rng(seed);
  const double cos_min = std::cos(opt.min_separation);
  std::vector<Vec3> sites;
  sites.reserve(opt.cells);
  const long max_draws = 1000L * opt.cells;
  for (long draws = 0; static_cast<int>(sites.size()) < opt.cells; ++draws) {
    if (draws >= max_draws)
      throw ConfigError(
          fmt::format("pattern.min_separation = {} is too large for {} pieces: use a smaller value",
                      opt.min_separation, opt.cells));
    const Vec3 v = rng.unit_vector();
    bool too_close = false;
    for (const Vec3& s : sites)
      if (dot(s, v) > cos_min || s == v) {
        too_close = true;
        break;
      }
    if (!too_close) sites.push_back(v);
  }

  Pattern p;
  p.kind = "voronoi";
  p.seed = seed;
  if (opt.rotation == "random") p.rotation = rng.rotation();
  const Vec3& d = opt.rotation_degrees;
  if (d.x != 0 || d.y != 0 || d.z != 0) p.rotation = rotation_from_euler_degrees(d) * p.rotation;
  p.parameters = {{"cells", opt.cells},
                  {"rotation", opt.rotation},
                  {"rotation_degrees", {d.x, d.y, d.z}},
                  {"min_separation", opt.min_separation}};
  p.fragments = spherical_voronoi(sites);
  const bool rotate = opt.rotation == "random" || d.x != 0 || d.y != 0 || d.z != 0;
  if (rotate)
    for (Fragment& f : p.fragments) {
      f.site = p.rotation * f.site;
      for (Vec3& v : f.outline) v = p.rotation * v;
    }
  return p;
}

}  // namespace sherd
