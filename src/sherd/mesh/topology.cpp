#include "sherd/mesh/topology.h"

#include <fmt/format.h>

#include <algorithm>
#include <numeric>

#include "sherd/base/errors.h"
#include "sherd/mesh/measure.h"
#include "sherd/mesh/weld.h"

namespace sherd {
namespace {

// A directed half of an edge; sorting by key groups the uses of each edge.
struct HalfEdge {
  std::uint64_t key;  // (min vertex << 32) | max vertex
  std::uint32_t tri;
  bool forward;  // traversed from the smaller to the larger vertex
};

// Sorted by (key, tri): a counting sort by the smaller vertex, then each
// bucket (the few edges that start at one vertex) by the larger one and the
// triangle; the same order as a comparison sort, in linear time.
std::vector<HalfEdge> sorted_half_edges(const TriMesh& mesh) {
  std::uint32_t top = 0;
  for (const auto& tri : mesh.triangles) top = std::max({top, tri[0], tri[1], tri[2]});
  std::vector<std::uint32_t> begin(mesh.triangles.empty() ? 1 : std::size_t{top} + 2, 0);
  for (const auto& tri : mesh.triangles)
    for (int k = 0; k < 3; ++k) ++begin[std::size_t{std::min(tri[k], tri[(k + 1) % 3])} + 1];
  for (std::size_t i = 1; i < begin.size(); ++i) begin[i] += begin[i - 1];
  std::vector<HalfEdge> h(3 * mesh.triangles.size());
  std::vector<std::uint32_t> next(begin.begin(), begin.end() - 1);
  for (std::uint32_t t = 0; t < mesh.triangles.size(); ++t) {
    const auto& tri = mesh.triangles[t];
    for (int k = 0; k < 3; ++k) {
      std::uint32_t a = tri[k], b = tri[(k + 1) % 3];
      std::uint64_t lo = std::min(a, b), hi = std::max(a, b);
      h[next[lo]++] = {(lo << 32) | hi, t, a < b};
    }
  }
  auto before = [](const HalfEdge& x, const HalfEdge& y) {
    return x.key != y.key ? x.key < y.key : x.tri < y.tri;
  };
  for (std::size_t v = 0; v + 1 < begin.size(); ++v)
    for (std::size_t i = begin[v] + 1; i < begin[v + 1];
         ++i)  // insertion sort: buckets hold a handful
      for (std::size_t j = i; j > begin[v] && before(h[j], h[j - 1]); --j)
        std::swap(h[j], h[j - 1]);
  return h;
}

class UnionFind {
 public:
  explicit UnionFind(std::size_t n) : parent_(n) { std::iota(parent_.begin(), parent_.end(), 0u); }
  std::uint32_t find(std::uint32_t a) {
    while (parent_[a] != a) a = parent_[a] = parent_[parent_[a]];
    return a;
  }
  void unite(std::uint32_t a, std::uint32_t b) {
    a = find(a);
    b = find(b);
    if (a != b) parent_[std::max(a, b)] = std::min(a, b);
  }

 private:
  std::vector<std::uint32_t> parent_;
};

// Component label per triangle, numbered 0.. in the order of first triangle.
std::vector<std::uint32_t> label_components(const TriMesh& mesh, const std::vector<HalfEdge>& h,
                                            std::size_t& count) {
  UnionFind uf(mesh.triangles.size());
  for (std::size_t i = 1; i < h.size(); ++i)
    if (h[i].key == h[i - 1].key) uf.unite(h[i].tri, h[i - 1].tri);
  std::vector<std::uint32_t> label(mesh.triangles.size());
  std::vector<std::uint32_t> root_label(mesh.triangles.size(), UINT32_MAX);
  count = 0;
  for (std::uint32_t t = 0; t < mesh.triangles.size(); ++t) {
    std::uint32_t r = uf.find(t);
    if (root_label[r] == UINT32_MAX) root_label[r] = static_cast<std::uint32_t>(count++);
    label[t] = root_label[r];
  }
  return label;
}

}  // namespace

std::string TopologyReport::summary(std::string_view volume_unit) const {
  std::string s = fmt::format("{} triangles, {} vertices, {} component{}, ", triangles, vertices,
                              components, components == 1 ? "" : "s");
  if (closed())
    s += "closed";
  else if (boundary_edges == 0)
    s += fmt::format("closed but not manifold ({} non-manifold edges)", non_manifold_edges);
  else
    s += fmt::format("open ({} boundary edges, {} non-manifold edges)", boundary_edges,
                     non_manifold_edges);
  s += consistently_oriented ? ", oriented"
                             : fmt::format(", {} misoriented edges", misoriented_edges);
  if (flat_triangles > 0)
    s += fmt::format(", {} zero-area triangle{}", flat_triangles, flat_triangles == 1 ? "" : "s");
  s += fmt::format(", volume {:.6g} {}", volume, volume_unit);
  return s;
}

TopologyReport analyze(const TriMesh& mesh) {
  TopologyReport r;
  r.triangles = mesh.triangles.size();
  r.vertices = mesh.vertices.size();
  r.volume = signed_volume(mesh);
  for (const auto& t : mesh.triangles) r.flat_triangles += is_flat(mesh, t) ? 1 : 0;
  auto h = sorted_half_edges(mesh);
  auto note_bad = [&](std::uint64_t key) {
    if (r.sample_bad_edges.size() < 5)
      r.sample_bad_edges.emplace_back(static_cast<std::uint32_t>(key >> 32),
                                      static_cast<std::uint32_t>(key));
  };
  for (std::size_t i = 0; i < h.size();) {
    std::size_t j = i;
    int forward = 0;
    while (j < h.size() && h[j].key == h[i].key) forward += h[j++].forward ? 1 : 0;
    auto uses = static_cast<int>(j - i);
    if (uses == 1) {
      ++r.boundary_edges;
      note_bad(h[i].key);
    } else if (uses > 2) {
      ++r.non_manifold_edges;
      note_bad(h[i].key);
    }
    // A closed, oriented surface walks each edge as often one way as the other.
    if (uses >= 2 && 2 * forward != uses) ++r.misoriented_edges;
    i = j;
  }
  r.consistently_oriented = r.misoriented_edges == 0;
  label_components(mesh, h, r.components);
  return r;
}

std::vector<TriMesh> split_components(const TriMesh& mesh) {
  std::size_t count = 0;
  auto label = label_components(mesh, sorted_half_edges(mesh), count);
  std::vector<std::vector<std::uint32_t>> members(count);
  for (std::uint32_t t = 0; t < mesh.triangles.size(); ++t) members[label[t]].push_back(t);
  std::vector<TriMesh> parts(count);
  std::vector<std::uint32_t> local(mesh.vertices.size(), UINT32_MAX);
  std::vector<std::uint32_t> owner(mesh.vertices.size(), UINT32_MAX);
  for (std::uint32_t c = 0; c < count; ++c) {
    TriMesh& part = parts[c];
    part.triangles.reserve(members[c].size());
    for (std::uint32_t t : members[c]) {
      std::array<std::uint32_t, 3> tri{};
      for (int k = 0; k < 3; ++k) {
        std::uint32_t v = mesh.triangles[t][k];
        // A vertex shared by two parts (touching at a point) is copied into each.
        if (owner[v] != c) {
          owner[v] = c;
          local[v] = static_cast<std::uint32_t>(part.vertices.size());
          part.vertices.push_back(mesh.vertices[v]);
        }
        tri[k] = local[v];
      }
      part.triangles.push_back(tri);
    }
  }
  return parts;
}

void require_closed(const TopologyReport& report, const std::string& what) {
  std::string example;
  if (!report.sample_bad_edges.empty())
    example = fmt::format(" (e.g. vertices {}-{})", report.sample_bad_edges[0].first,
                          report.sample_bad_edges[0].second);
  if (!report.closed())
    throw GeometryError(
        fmt::format("{} is not closed: {} boundary edges, {} non-manifold edges{}; "
                    "repair it in a mesh editor or use a closed solid",
                    what, report.boundary_edges, report.non_manifold_edges, example));
  if (!report.consistently_oriented)
    throw GeometryError(
        fmt::format("{} is closed but not consistently oriented: {} edges are walked the same way "
                    "by both triangles; recalculate normals in a mesh editor",
                    what, report.misoriented_edges));
}

}  // namespace sherd
