#include "sherd/fracture/hierarchical.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numbers>
#include <string>
#include <unordered_map>

#include "sherd/base/errors.h"
#include "sherd/base/rng.h"
#include "sherd/fracture/sphere.h"
#include "sherd/fracture/spherical_polygon.h"

namespace sherd {
namespace {

constexpr double kFourPi = 4 * std::numbers::pi;
// Halves must keep every vertex this far (as a cosine) inside a hemisphere,
// so that later gnomonic projections stay well conditioned.
constexpr double kHemisphereMargin = 1e-3;

// Inserts x into the edge q -> p of another fragment (the neighbour across the
// split edge p -> q), or into q -> other -> p when the other crossing of the
// same split was inserted there first, keeping the points ordered from q.
bool insert_on_reverse_edge(std::vector<std::vector<Vec3>>& outlines, std::size_t skip,
                            const Vec3& p, const Vec3& q, const Vec3& x, const Vec3& other) {
  for (std::size_t f = 0; f < outlines.size(); ++f) {
    if (f == skip) continue;
    auto& o = outlines[f];
    const std::size_t n = o.size();
    for (std::size_t i = 0; i < n; ++i) {
      if (!(o[i] == q)) continue;
      std::size_t at;
      if (o[(i + 1) % n] == p)
        at = i + 1;
      else if (o[(i + 1) % n] == other && o[(i + 2) % n] == p)
        at = arc_length(q, x) < arc_length(q, other) ? i + 1 : i + 2;
      else
        continue;
      if (at > n) at -= n;
      o.insert(o.begin() + static_cast<std::ptrdiff_t>(at == 0 ? n : at), x);
      return true;
    }
  }
  return false;
}

struct Key {
  std::uint64_t a, b;
  bool operator==(const Key&) const = default;
};
struct KeyHash {
  std::size_t operator()(const Key& k) const { return k.a * 0x9E3779B97F4A7C15ull ^ k.b; }
};

std::uint64_t vertex_hash(const Vec3& v) {
  std::uint64_t h = 1469598103934665603ull;
  for (double c : {v.x, v.y, v.z}) {
    std::uint64_t bits;
    std::memcpy(&bits, &c, sizeof bits);
    h = (h ^ bits) * 1099511628211ull;
  }
  return h;
}

// Fragments sharing an edge (same vertices, reversed), sorted and unique.
std::vector<std::vector<int>> shared_edge_neighbours(
    const std::vector<std::vector<Vec3>>& outlines) {
  std::unordered_map<Key, int, KeyHash> owner;
  for (std::size_t f = 0; f < outlines.size(); ++f) {
    const auto& o = outlines[f];
    for (std::size_t i = 0; i < o.size(); ++i)
      owner[{vertex_hash(o[i]), vertex_hash(o[(i + 1) % o.size()])}] = static_cast<int>(f);
  }
  std::vector<std::vector<int>> out(outlines.size());
  for (std::size_t f = 0; f < outlines.size(); ++f) {
    const auto& o = outlines[f];
    for (std::size_t i = 0; i < o.size(); ++i) {
      auto it = owner.find({vertex_hash(o[(i + 1) % o.size()]), vertex_hash(o[i])});
      if (it != owner.end() && it->second != static_cast<int>(f)) out[f].push_back(it->second);
    }
    std::sort(out[f].begin(), out[f].end());
    out[f].erase(std::unique(out[f].begin(), out[f].end()), out[f].end());
  }
  return out;
}

void check_keys(const nlohmann::json& j, const char* where,
                std::initializer_list<const char*> known) {
  for (auto it = j.begin(); it != j.end(); ++it) {
    if (std::none_of(known.begin(), known.end(), [&](const char* k) { return it.key() == k; }))
      throw ConfigError(fmt::format("{}.{} is not a known setting: remove it or check its spelling",
                                    where, it.key()));
  }
}

template <class T>
void read(const nlohmann::json& j, const char* key, const char* where, T& out) {
  if (!j.contains(key)) return;
  try {
    out = j.at(key).get<T>();
  } catch (const nlohmann::json::exception&) {
    throw ConfigError(
        fmt::format("{}.{} = {} has the wrong type: use a number", where, key, j.at(key).dump()));
  }
}

}  // namespace

void validate(const HierarchicalOptions& opt) {
  if (opt.pieces < 2 || opt.pieces > 1000)
    throw ConfigError(
        fmt::format("pattern.pieces = {} is out of range: use 2 to 1000", opt.pieces));
  if (!(opt.r > 1 && opt.r <= 1e6))
    throw ConfigError(fmt::format(
        "pattern.hierarchical.r = {} is out of range: use a ratio above 1 (paper: 4)", opt.r));
  if (!(opt.max_elongation == 0 || (opt.max_elongation >= 1 && opt.max_elongation <= 1e6)))
    throw ConfigError(fmt::format(
        "pattern.hierarchical.max_elongation = {} is out of range: use 1 or more (2: no "
        "slivers), or 0 for any shape (the paper's Algorithm 1)",
        opt.max_elongation));
  if (opt.max_attempts_per_split < 1 || opt.max_attempts_per_split > 1000000)
    throw ConfigError(fmt::format(
        "pattern.hierarchical.max_attempts_per_split = {} is out of range: use 1 to 1000000",
        opt.max_attempts_per_split));
  validate(opt.curve);
}

HierarchicalOptions hierarchical_options_from_json(const nlohmann::json& pattern) {
  HierarchicalOptions opt;
  if (!pattern.is_object()) throw ConfigError("pattern must be a JSON object");
  read(pattern, "pieces", "pattern", opt.pieces);
  if (pattern.contains("hierarchical")) {
    const auto& h = pattern.at("hierarchical");
    if (!h.is_object()) throw ConfigError("pattern.hierarchical must be a JSON object");
    check_keys(
        h, "pattern.hierarchical",
        {"m", "n", "R", "A", "rho", "sigma", "r", "max_elongation", "max_attempts_per_split"});
    const char* where = "pattern.hierarchical";
    read(h, "m", where, opt.curve.m);
    read(h, "n", where, opt.curve.n);
    read(h, "R", where, opt.curve.jitter);
    read(h, "A", where, opt.curve.amplitude);
    read(h, "rho", where, opt.curve.decay);
    read(h, "sigma", where, opt.curve.smoothing);
    read(h, "r", where, opt.r);
    read(h, "max_elongation", where, opt.max_elongation);
    read(h, "max_attempts_per_split", where, opt.max_attempts_per_split);
  }
  validate(opt);
  return opt;
}

nlohmann::json to_json(const HierarchicalOptions& opt) {
  return {{"pieces", opt.pieces},
          {"hierarchical",
           {{"m", opt.curve.m},
            {"n", opt.curve.n},
            {"R", opt.curve.jitter},
            {"A", opt.curve.amplitude},
            {"rho", opt.curve.decay},
            {"sigma", opt.curve.smoothing},
            {"r", opt.r},
            {"max_elongation", opt.max_elongation},
            {"max_attempts_per_split", opt.max_attempts_per_split}}},
          {"rotation_degrees",
           {opt.rotation_degrees.x, opt.rotation_degrees.y, opt.rotation_degrees.z}}};
}

Pattern hierarchical_pattern(const HierarchicalOptions& opt, std::uint64_t seed,
                             std::vector<SplitRecord>* splits) {
  validate(opt);
  Rng rng(seed);
  const auto fail = [&](const std::string& what) {
    const FractalOptions& c = opt.curve;
    return ConfigError(fmt::format(
        "pattern.hierarchical: {} in {} attempts (pieces {}, r {}, m {}, n {}, R {}, A {}, rho {}, "
        "sigma {}, max_elongation {}, seed {}): raise r, max_elongation or "
        "max_attempts_per_split, or lower A or pieces",
        what, opt.max_attempts_per_split, opt.pieces, opt.r, c.m, c.n, c.jitter, c.amplitude,
        c.decay, c.smoothing, opt.max_elongation, seed));
  };
  // Algorithm 1: P and its complement, from a first curve that is simple.
  std::vector<std::vector<Vec3>> outlines;
  std::vector<double> areas;
  for (int attempt = 0; attempt < opt.max_attempts_per_split && outlines.empty(); ++attempt) {
    auto p = random_fractal_polygon(opt.curve, rng);
    if (!is_simple(p)) continue;
    const double a = spherical_polygon_area(p);
    areas = {a, kFourPi - a};
    outlines.push_back(reversed(p));
    outlines.insert(outlines.begin(), std::move(p));
  }
  if (outlines.empty()) throw fail("no simple first fracture line was drawn");
  std::vector<char> fits{0, 0}, first_sides{1, 1};
  if (splits) splits->clear();
  while (static_cast<int>(outlines.size()) < opt.pieces) {
    // The largest fragment, but first any that does not fit a hemisphere.
    std::size_t f = 0;
    for (std::size_t i = 1; i < outlines.size(); ++i)
      if (std::pair(!fits[i], areas[i]) > std::pair(!fits[f], areas[f])) f = i;
    bool done = false;
    for (int attempt = 1; attempt <= opt.max_attempts_per_split && !done; ++attempt) {
      const auto curve = random_fractal_polygon(opt.curve, rng);
      auto split = split_by_curve(outlines[f], curve);
      if (!split) continue;
      const double a_in = spherical_polygon_area(split->inside);
      const double a_out = spherical_polygon_area(split->outside);
      if (!(a_in > 0 && a_out > 0) || std::abs(a_in + a_out - areas[f]) > 1e-9) continue;
      if (!(std::max(a_in / a_out, a_out / a_in) < opt.r)) continue;
      // No slivers: a child holds every piece (128 samples keep the test cheap).
      if (opt.max_elongation > 0 &&
          (spherical_elongation(split->inside, 128) > opt.max_elongation ||
           spherical_elongation(split->outside, 128) > opt.max_elongation))
        continue;
      // The two sides of the first curve span near-antipodal points, and so
      // do the halves they split into (near-lunes); every later half must
      // fit an open hemisphere, as the paper requires.
      const bool fits_in = hemisphere_centre(split->inside, kHemisphereMargin, a_in).has_value();
      const bool fits_out = hemisphere_centre(split->outside, kHemisphereMargin, a_out).has_value();
      if (!first_sides[f] && !(fits_in && fits_out)) continue;
      // Accept: the crossings also split the neighbours' edges, so that every
      // boundary stays shared vertex for vertex.
      const auto& old = outlines[f];
      for (int k = 0; k < 2; ++k) {
        const std::size_t e = static_cast<std::size_t>(split->polygon_edge[k]);
        if (!insert_on_reverse_edge(outlines, f, old[e], old[(e + 1) % old.size()],
                                    split->crossing[k], split->crossing[1 - k]))
          throw GeometryError(
              "hierarchical fracture: a split edge has no neighbour (internal error)");
      }
      if (splits) splits->push_back({static_cast<int>(f), areas[f], a_in, a_out, attempt});
      outlines[f] = std::move(split->inside);
      areas[f] = a_in;
      fits[f] = fits_in;
      first_sides[f] = false;
      outlines.push_back(std::move(split->outside));
      areas.push_back(a_out);
      fits.push_back(fits_out);
      first_sides.push_back(false);
      done = true;
    }
    if (!done)
      throw fail(fmt::format("no acceptable split of fragment {} of {}", f + 1, outlines.size()));
  }
  Pattern pattern;
  pattern.kind = "hierarchical";
  pattern.seed = seed;
  pattern.rotation = rotation_from_euler_degrees(opt.rotation_degrees);
  pattern.parameters = to_json(opt);
  const auto neighbours = shared_edge_neighbours(outlines);
  for (std::size_t f = 0; f < outlines.size(); ++f) {
    Fragment fragment;
    fragment.site = pattern.rotation * interior_point(outlines[f]);
    fragment.outline.reserve(outlines[f].size());
    for (const Vec3& v : outlines[f]) fragment.outline.push_back(pattern.rotation * v);
    fragment.neighbours = neighbours[f];
    pattern.fragments.push_back(std::move(fragment));
  }
  return pattern;
}

}  // namespace sherd
