#include "sherd/fracture/fractal_curve.h"

#include <fmt/format.h>

#include <cmath>
#include <numbers>
#include <string>

#include "sherd/base/errors.h"
#include "sherd/fracture/sphere.h"

namespace sherd {
namespace {

[[noreturn]] void out_of_range(const char* field, const std::string& value, const char* range) {
  throw ConfigError(
      fmt::format("pattern.hierarchical.{} = {} is out of range: use {}", field, value, range));
}

// The tangent at p along the curve through its neighbours, and the mean arc
// length of its two edges.
void local_frame(const Vec3& prev, const Vec3& p, const Vec3& next, Vec3& along, Vec3& across,
                 double& mean_edge) {
  mean_edge = 0.5 * (arc_length(prev, p) + arc_length(p, next));
  Vec3 d = next - prev;
  d -= p * dot(d, p);
  along = normalized(d);
  across = cross(p, along);
}

}  // namespace

void validate(const FractalOptions& opt) {
  if (opt.m < 3 || opt.m > 64) out_of_range("m", std::to_string(opt.m), "3 to 64");
  if (opt.n < 0 || opt.n > 10) out_of_range("n", std::to_string(opt.n), "0 to 10");
  if (!(opt.jitter >= 0 && opt.jitter <= 0.5))
    out_of_range("R", fmt::format("{}", opt.jitter), "0 to 0.5");
  if (!(opt.amplitude >= 0 && opt.amplitude <= 1))
    out_of_range("A", fmt::format("{}", opt.amplitude), "0 to 1");
  if (!(opt.decay > 0 && opt.decay <= 1))
    out_of_range("rho", fmt::format("{}", opt.decay), "a value above 0 and at most 1");
  if (!(opt.smoothing >= 0 && opt.smoothing <= 1))
    out_of_range("sigma", fmt::format("{}", opt.smoothing), "0 to 1");
}

std::vector<Vec3> random_fractal_polygon(const FractalOptions& opt, Rng& rng) {
  validate(opt);
  const Mat3 q = rng.rotation();
  std::vector<Vec3> p;
  p.reserve(static_cast<std::size_t>(opt.m) << opt.n);
  for (int i = 0; i < opt.m; ++i) {
    const double t = 2 * std::numbers::pi * i / opt.m;
    p.push_back(q * Vec3{std::cos(t), std::sin(t), 0});
  }
  double jitter = opt.jitter, amplitude = opt.amplitude;
  // New points are every point at depth 0, then every other one (the
  // midpoints); each round perturbs them from a snapshot of the curve.
  int first = 0, stride = 1;
  std::vector<Vec3> moved;
  for (int depth = 0;; ++depth) {
    const int size = static_cast<int>(p.size());
    moved.assign(p.begin(), p.end());
    for (int i = first; i < size; i += stride) {
      Vec3 along, across;
      double a;
      local_frame(p[(i - 1 + size) % size], p[i], p[(i + 1) % size], along, across, a);
      const double s = a * jitter * rng.signed_unit();
      const double t = a * amplitude * rng.signed_unit();
      moved[i] = normalized(p[i] + along * s + across * t);
    }
    p.swap(moved);
    if (depth == opt.n) break;
    std::vector<Vec3> finer;
    finer.reserve(2 * p.size());
    for (int i = 0; i < size; ++i) {
      finer.push_back(p[i]);
      finer.push_back(normalized(p[i] + p[(i + 1) % size]));
    }
    p.swap(finer);
    first = 1, stride = 2;
    jitter *= opt.decay;
    amplitude *= opt.decay;
  }
  if (opt.smoothing > 0) {
    // 5-tap Gaussian with sigma = 1 sample, circular.
    const double w1 = std::exp(-0.5), w2 = std::exp(-2.0), total = 1 + 2 * w1 + 2 * w2;
    const int size = static_cast<int>(p.size());
    std::vector<Vec3> out(p.size());
    for (int i = 0; i < size; ++i) {
      const Vec3 s = (p[i] + (p[(i + 1) % size] + p[(i - 1 + size) % size]) * w1 +
                      (p[(i + 2) % size] + p[(i - 2 + size) % size]) * w2) /
                     total;
      out[i] = normalized(p[i] * (1 - opt.smoothing) + s * opt.smoothing);
    }
    p.swap(out);
  }
  return p;
}

}  // namespace sherd
