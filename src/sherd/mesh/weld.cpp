#include "sherd/mesh/weld.h"

#include <bit>
#include <cstdint>
#include <cstring>
#include <limits>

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

}  // namespace sherd
