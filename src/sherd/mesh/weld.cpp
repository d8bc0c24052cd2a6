#include "sherd/mesh/weld.h"

#include <algorithm>
#include <bit>
#include <cstdint>
#include <cstring>
#include <limits>
#include <unordered_map>

namespace sherd {
namespace {

constexpr std::uint32_t kEmpty = std::numeric_limits<std::uint32_t>::max();

std::uint64_t bits(double d) {
  d += 0.0;  // -0.0 becomes +0.0, so both hash alike
  return std::bit_cast<std::uint64_t>(d);
}

std::size_t hash(const Vec3& p) {
  std::uint64_t h = bits(p.x) * 0x9E3779B97F4A7C15ull;
  h ^= bits(p.y) + 0x7F4A7C159E3779B9ull + (h << 6) + (h >> 2);
  h ^= bits(p.z) + 0x94D049BB133111EBull + (h << 6) + (h >> 2);
  h ^= h >> 31;
  h *= 0xBF58476D1CE4E5B9ull;
  h ^= h >> 29;
  return static_cast<std::size_t>(h);
}

// Removes vertices that only degenerate (dropped) triangles used.
void compact(TriMesh& m) {
  constexpr std::uint32_t kUnused = std::numeric_limits<std::uint32_t>::max();
  std::vector<std::uint32_t> id(m.vertices.size(), kUnused);
  for (const auto& t : m.triangles)
    for (auto i : t) id[i] = 0;
  std::uint32_t next = 0;
  for (std::size_t i = 0; i < id.size(); ++i)
    if (id[i] == 0) {
      m.vertices[next] = m.vertices[i];
      id[i] = next++;
    }
  m.vertices.resize(next);
  for (auto& t : m.triangles)
    for (auto& i : t) i = id[i];
}

}  // namespace

Welder::Welder(std::size_t expected) {
  // Scans repeat each position about six times, so the distinct ones fill
  // well under half of a table sized for all of them.
  std::size_t cap = 16;
  while (cap < expected) cap <<= 1;
  slots_.assign(cap, kEmpty);
  mask_ = cap - 1;
  vertices_.reserve(expected / 4 + 16);
}

std::uint32_t Welder::add(const Vec3& p) {
  if (2 * vertices_.size() >= slots_.size()) {  // keep the load under one half
    std::vector<std::uint32_t> old(slots_.size() * 2, kEmpty);
    old.swap(slots_);
    mask_ = slots_.size() - 1;
    for (std::uint32_t id = 0; id < vertices_.size(); ++id) {
      std::size_t h = hash(vertices_[id]) & mask_;
      while (slots_[h] != kEmpty) h = (h + 1) & mask_;
      slots_[h] = id;
    }
  }
  std::size_t h = hash(p) & mask_;
  while (true) {
    std::uint32_t s = slots_[h];
    if (s == kEmpty) {
      auto id = static_cast<std::uint32_t>(vertices_.size());
      vertices_.push_back(p);
      slots_[h] = id;
      return id;
    }
    const Vec3& q = vertices_[s];
    if (q.x == p.x && q.y == p.y && q.z == p.z) return s;
    h = (h + 1) & mask_;
  }
}

TriMesh weld(const TriMesh& mesh, WeldStats* stats) {
  TriMesh out;
  out.triangles.reserve(mesh.triangles.size());
  Welder welder(mesh.vertices.size());
  // Map each old vertex lazily, so vertices no triangle uses disappear.
  constexpr std::uint32_t kUnmapped = std::numeric_limits<std::uint32_t>::max();
  std::vector<std::uint32_t> remap(mesh.vertices.size(), kUnmapped);
  std::size_t dropped = 0;
  for (const auto& t : mesh.triangles) {
    std::array<std::uint32_t, 3> n{};
    for (int k = 0; k < 3; ++k) {
      std::uint32_t& r = remap[t[k]];
      if (r == kUnmapped) r = welder.add(mesh.vertices[t[k]]);
      n[k] = r;
    }
    if (n[0] == n[1] || n[1] == n[2] || n[0] == n[2]) {
      ++dropped;
      continue;
    }
    out.triangles.push_back(n);
  }
  out.vertices = std::move(welder.vertices());
  if (dropped > 0) compact(out);
  if (stats) *stats = {mesh.vertices.size(), out.vertices.size(), dropped};
  return out;
}

bool is_flat(const TriMesh& mesh, const std::array<std::uint32_t, 3>& t) {
  if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) return false;
  const Vec3& a = mesh.vertices[t[0]];
  const Vec3 n = cross(mesh.vertices[t[1]] - a, mesh.vertices[t[2]] - a);
  return n.x == 0 && n.y == 0 && n.z == 0;
}

std::size_t mend_flat_triangles(TriMesh& mesh) {
  std::vector<std::uint32_t> queue;
  for (std::uint32_t t = 0; t < mesh.triangles.size(); ++t)
    if (is_flat(mesh, mesh.triangles[t])) queue.push_back(t);
  if (queue.empty()) return 0;
  // Directed edge u -> v: the triangles that walk it.
  auto key = [](std::uint32_t u, std::uint32_t v) { return (std::uint64_t{u} << 32) | v; };
  std::unordered_map<std::uint64_t, std::vector<std::uint32_t>> walks;
  walks.reserve(3 * mesh.triangles.size());
  auto edges = [&](std::uint32_t t, bool add) {
    const auto& c = mesh.triangles[t];
    for (int k = 0; k < 3; ++k) {
      auto& list = walks[key(c[k], c[(k + 1) % 3])];
      if (add)
        list.push_back(t);
      else
        list.erase(std::remove(list.begin(), list.end(), t), list.end());
    }
  };
  for (std::uint32_t t = 0; t < mesh.triangles.size(); ++t) edges(t, true);
  std::vector<char> gone(mesh.triangles.size(), 0);
  std::size_t mended = 0;
  // A split can leave a flat half (its far corner on the line too); those are queued, and
  // each round of the queue mends at least one triangle or stops.
  for (std::size_t round = 0; !queue.empty() && round < 8; ++round) {
    const std::size_t before = mended;
    std::vector<std::uint32_t> next;
    for (std::uint32_t t : queue) {
      if (gone[t] || !is_flat(mesh, mesh.triangles[t])) continue;
      const auto c = mesh.triangles[t];
      // The longest edge x -> y (the first of equals); m, the corner opposite, lies on it.
      int longest = 0;
      double most = -1;
      for (int k = 0; k < 3; ++k) {
        const double l = squared_norm(mesh.vertices[c[(k + 1) % 3]] - mesh.vertices[c[k]]);
        if (l > most) most = l, longest = k;
      }
      const std::uint32_t x = c[longest], y = c[(longest + 1) % 3], m = c[(longest + 2) % 3];
      const auto& across = walks[key(y, x)];
      if (across.size() != 1 || walks[key(x, y)].size() != 1 || gone[across[0]]) {
        next.push_back(t);
        continue;
      }
      const std::uint32_t n = across[0];
      const auto nc = mesh.triangles[n];
      int at = 0;
      while (!(nc[at] == y && nc[(at + 1) % 3] == x)) ++at;
      const std::uint32_t d = nc[(at + 2) % 3];
      edges(t, false);
      edges(n, false);
      gone[t] = 1;
      mesh.triangles[n] = {y, m, d};
      mesh.triangles.push_back({m, x, d});
      gone.push_back(0);
      const auto second = static_cast<std::uint32_t>(mesh.triangles.size() - 1);
      edges(n, true);
      edges(second, true);
      ++mended;
      for (std::uint32_t half : {n, second}) {
        // A half that is an existing triangle the other way round (a fold: the flat one's
        // long corner had only three triangles) goes with it: the pair covered nothing.
        const auto h = mesh.triangles[half];
        std::uint32_t twin = kEmpty;
        for (std::uint32_t o : walks[key(h[1], h[0])]) {
          const auto& oc = mesh.triangles[o];
          if (o != half && std::find(oc.begin(), oc.end(), h[2]) != oc.end()) twin = o;
        }
        if (twin != kEmpty) {
          edges(half, false);
          edges(twin, false);
          gone[half] = gone[twin] = 1;
        } else if (is_flat(mesh, h)) {
          next.push_back(half);
        }
      }
    }
    if (mended == before) break;
    queue = std::move(next);
  }
  std::size_t kept = 0;
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
    if (!gone[t]) mesh.triangles[kept++] = mesh.triangles[t];
  mesh.triangles.resize(kept);
  return mended;
}

}  // namespace sherd
