#include "sherd/mesh/weld.h"

#include <bit>
#include <cstdint>
#include <cstring>
#include <limits>

namespace sherd {
namespace {

// Open-addressing table from exact positions to new vertex ids: several
// times faster than std::unordered_map on millions of corners.
class PositionTable {
 public:
  explicit PositionTable(std::size_t expected) {
    std::size_t cap = 16;
    while (cap < expected * 2) cap <<= 1;
    slots_.assign(cap, kEmpty);
    mask_ = cap - 1;
  }

  // Returns the id of p, inserting it into `out` when new.
  std::uint32_t find_or_insert(const Vec3& p, std::vector<Vec3>& out) {
    std::size_t h = hash(p) & mask_;
    while (true) {
      std::uint32_t s = slots_[h];
      if (s == kEmpty) {
        auto id = static_cast<std::uint32_t>(out.size());
        out.push_back(p);
        slots_[h] = id;
        return id;
      }
      const Vec3& q = out[s];
      if (q.x == p.x && q.y == p.y && q.z == p.z) return s;
      h = (h + 1) & mask_;
    }
  }

 private:
  static constexpr std::uint32_t kEmpty = std::numeric_limits<std::uint32_t>::max();

  static std::uint64_t bits(double d) {
    d += 0.0;  // -0.0 becomes +0.0, so both hash alike
    return std::bit_cast<std::uint64_t>(d);
  }
  static std::size_t hash(const Vec3& p) {
    std::uint64_t h = bits(p.x) * 0x9E3779B97F4A7C15ull;
    h ^= bits(p.y) + 0x7F4A7C159E3779B9ull + (h << 6) + (h >> 2);
    h ^= bits(p.z) + 0x94D049BB133111EBull + (h << 6) + (h >> 2);
    h ^= h >> 31;
    h *= 0xBF58476D1CE4E5B9ull;
    h ^= h >> 29;
    return static_cast<std::size_t>(h);
  }

  std::vector<std::uint32_t> slots_;
  std::size_t mask_ = 0;
};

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

TriMesh weld(const TriMesh& mesh, WeldStats* stats) {
  TriMesh out;
  out.triangles.reserve(mesh.triangles.size());
  PositionTable table(mesh.vertices.size());
  // Map each old vertex lazily, so vertices no triangle uses disappear.
  constexpr std::uint32_t kUnmapped = std::numeric_limits<std::uint32_t>::max();
  std::vector<std::uint32_t> remap(mesh.vertices.size(), kUnmapped);
  std::size_t dropped = 0;
  for (const auto& t : mesh.triangles) {
    std::array<std::uint32_t, 3> n{};
    for (int k = 0; k < 3; ++k) {
      std::uint32_t& r = remap[t[k]];
      if (r == kUnmapped) r = table.find_or_insert(mesh.vertices[t[k]], out.vertices);
      n[k] = r;
    }
    if (n[0] == n[1] || n[1] == n[2] || n[0] == n[2]) {
      ++dropped;
      continue;
    }
    out.triangles.push_back(n);
  }
  if (dropped > 0) compact(out);
  if (stats) *stats = {mesh.vertices.size(), out.vertices.size(), dropped};
  return out;
}

}  // namespace sherd
