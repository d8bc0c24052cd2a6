#include "sherd/search/bed_height.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "sherd/base/rng.h"
#include "sherd/search/metrics.h"
#include "sherd/search/size_bound.h"

namespace sherd {

std::vector<Vec3> surface_points(const TriMesh& mesh, int count) {
  std::vector<Vec3> points;
  if (mesh.vertices.empty() || count <= 0) return points;
  const std::size_t n = static_cast<std::size_t>(count);
  const std::size_t stride = std::max<std::size_t>(1, mesh.vertices.size() / n);
  for (std::size_t i = 0; i < mesh.vertices.size(); i += stride) points.push_back(mesh.vertices[i]);
  std::vector<double> cumulative;
  cumulative.reserve(mesh.triangles.size());
  double total = 0;
  for (const auto& t : mesh.triangles) {
    const Vec3 &a = mesh.vertices[t[0]], &b = mesh.vertices[t[1]], &c = mesh.vertices[t[2]];
    total += 0.5 * norm(cross(b - a, c - a));
    cumulative.push_back(total);
  }
  if (!(total > 0)) return points;
  Rng rng(0xbedf17);
  for (std::size_t k = 0; k < n; ++k) {
    const double at = rng.uniform() * total;
    const std::size_t i = static_cast<std::size_t>(
        std::lower_bound(cumulative.begin(), cumulative.end(), at) - cumulative.begin());
    const auto& t = mesh.triangles[std::min(i, mesh.triangles.size() - 1)];
    double u = rng.uniform(), v = rng.uniform();
    if (u + v > 1) u = 1 - u, v = 1 - v;
    const Vec3 &a = mesh.vertices[t[0]], &b = mesh.vertices[t[1]], &c = mesh.vertices[t[2]];
    points.push_back(a + (b - a) * u + (c - a) * v);
  }
  return points;
}

namespace {

// The hull faces a piece is tried lying on (print tries 48): the sample's pieces are rough.
constexpr int kHullFaces = 12;

// Size across (metrics.h): the least caliper width of the points projected on the plane through
// O across their mean direction.
double size_across(const std::vector<Vec3>& points) {
  Vec3 mean{0, 0, 0};
  for (const Vec3& p : points)
    if (norm(p) > 0) mean += normalized(p);
  if (!(norm(mean) > 0)) return 0;
  const Vec3 c = normalized(mean);
  const Vec3 helper = std::abs(c.x) < 0.9 ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
  const Vec3 e1 = normalized(cross(c, helper)), e2 = cross(c, e1);
  std::vector<std::pair<double, double>> flat;
  flat.reserve(points.size());
  for (const Vec3& p : points) flat.emplace_back(dot(p, e1), dot(p, e2));
  return min_width(std::move(flat));
}

}  // namespace

BedCount sample_bed_fit(const std::vector<Vec3>& points, const PatternFactory& factory, int pieces,
                        int sample, const Bed& bed, double margin, double thickness,
                        const ShellGrid* grid) {
  const auto t0 = std::chrono::steady_clock::now();
  BedCount out;
  out.pieces = pieces;
  constexpr int kRotations = 4;
  for (int k = 0; k < sample; ++k) {
    const std::uint64_t seed = 1 + static_cast<std::uint64_t>(k / kRotations);
    const Mat3 q = candidate_rotation(seed, k % kRotations);
    const Mat3 qt = transpose(q);
    const Pattern base = factory(seed);
    const PatternLocator locator(base, MetricOptions{}.locator_edge_deg);
    std::vector<std::vector<Vec3>> outer(base.fragments.size());
    int hint = -1;
    for (const Vec3& p : points) {
      if (!(norm(p) > 0)) continue;
      const int f = locator.locate(qt * normalized(p), &hint);
      if (f >= 0) outer[static_cast<std::size_t>(f)].push_back(p);
    }
    BedSample s;
    s.narrowest = 1e300;
    for (const auto& piece : outer) {
      if (piece.size() < 4) continue;  // a sector over an open mouth
      std::vector<Vec3> all = piece;
      for (const Vec3& p : piece)
        if (norm(p) > thickness) all.push_back(p * (1 - thickness / norm(p)));
      const std::vector<Vec3> hull = hull_vertices(all);
      const BedFit fit = best_bed_fit(hull, radial_directions(piece), bed, margin, kHullFaces);
      if (fit.misfit > s.misfit) s.misfit = fit.misfit, s.largest = fit;
      s.narrowest = std::min(s.narrowest, size_across(piece));
    }
    if (grid) {
      MetricOptions opt;
      opt.require_magnets = false;
      opt.allow_empty = true;
      s.narrowest = estimate_metrics(base, locator, q, *grid, opt).min_size_across;
    }
    if (s.misfit > 0) out.samples.push_back(s);
  }
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

double fitting_scale(const BedCount& count, double need, double fit_margin, double most,
                     int* best) {
  double scale = 0;
  for (std::size_t i = 0; i < count.samples.size(); ++i) {
    const BedSample& s = count.samples[i];
    if (!(s.misfit > 0) || !(s.narrowest > 0)) continue;
    const double high = std::min(most, fit_margin / s.misfit);  // the bed's bound
    const double low = need / s.narrowest;                      // the size rule's
    if (low <= high && high > scale) {
      scale = high;
      if (best) *best = static_cast<int>(i);
    }
  }
  return scale;
}

int least_misfit(const BedCount& count) {
  int best = -1;
  for (std::size_t i = 0; i < count.samples.size(); ++i)
    if (best < 0 || count.samples[i].misfit < count.samples[static_cast<std::size_t>(best)].misfit)
      best = static_cast<int>(i);
  return best;
}

double core_section_scale(double reach_x, double reach_y, double inset, const Bed& bed,
                          double margin) {
  const double long_side = std::max(bed.x, bed.y) - 2 * margin;
  const double short_side = std::min(bed.x, bed.y) - 2 * margin;
  const double a = std::max(reach_x, reach_y), b = std::min(reach_x, reach_y);
  if (!(a > 0) || !(b > 0) || !(short_side > 0)) return 0;
  return std::min((long_side + inset) / a, (short_side + inset) / b);
}

HeightForBed height_for_bed(const std::vector<Vec3>& points, double height,
                            const CountFactory& factory, const HeightRule& rule) {
  const auto t0 = std::chrono::steady_clock::now();
  HeightForBed out;
  auto done = [&](double h, const BedCount& count, int index) {
    out.height = h;
    out.pieces = count.pieces;
    if (index >= 0) out.largest = count.samples[static_cast<std::size_t>(index)].largest;
    out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return out;
  };
  auto lowered = [&](double scale) {
    return std::min(height, 10 * std::floor(height * scale / 10 + 1e-9));
  };
  // The counts the search tries: the asked one, then fewer (larger pieces): halfway to the
  // fewest, and the fewest.
  std::vector<int> counts{rule.pieces};
  if (const int half = (rule.pieces + rule.fewest) / 2; half > rule.fewest && half < rule.pieces)
    counts.push_back(half);
  if (rule.pieces > rule.fewest) counts.push_back(rule.fewest);
  // The core's sections must fit too (1e300: not known).
  const double core = rule.core_scale > 0 ? kBedFitMargin * rule.core_scale : 1e300;
  std::vector<BedCount> seen;
  bool fitted = false;  // a pattern of a count tried fits the bed here, but is too narrow
  for (int n : counts) {
    auto of_count = [&](std::uint64_t seed) { return factory(n, seed); };
    seen.push_back(
        sample_bed_fit(points, of_count, n, rule.sample, rule.bed, rule.margin, rule.thickness));
    out.sampled += static_cast<int>(seen.back().samples.size());
    const BedCount& count = seen.back();
    if (!rule.height_auto) {
      // Fewer pieces are larger: when the asked count's best does not fit, none does.
      const int best = least_misfit(count);
      if (best < 0) return done(height, count, best);
      const double misfit = count.samples[static_cast<std::size_t>(best)].misfit;
      return done(misfit > kBedTolerance ? 0 : height, count, best);
    }
    // A pattern wide enough that may fit here (within kBedTolerance): the search decides,
    // exactly.
    int fits = -1;
    for (std::size_t i = 0; i < count.samples.size(); ++i) {
      const BedSample& s = count.samples[i];
      if (s.misfit <= kBedTolerance && s.narrowest >= rule.need &&
          (fits < 0 || s.misfit < count.samples[static_cast<std::size_t>(fits)].misfit))
        fits = static_cast<int>(i);
    }
    if (fits >= 0 && !(core < 1)) return done(height, count, fits);
    // A pattern fits the bed but is too narrow: fewer pieces, or a growth, may do; lower would
    // be narrower still (the search decides: its estimate is not the sample's).
    const int least = least_misfit(count);
    if (least < 0 || count.samples[static_cast<std::size_t>(least)].misfit <= kBedTolerance) {
      fitted = true;
      continue;
    }
    if (fitted) continue;
    int best = -1;
    const double scale =
        fitting_scale(count, rule.need * kBedSizeMargin, kBedFitMargin, std::min(1.0, core), &best);
    if (scale > 0 && lowered(scale) > 0) return done(lowered(scale), count, best);
  }
  // No count fits at this height or lower. Too small for the size rule even at the fewest
  // pieces, the build grows the shape to the height they would be wide enough at (size_bound.h):
  // a verdict when no count fits the bed there.
  const BedCount& fewest = seen.back();
  double widest = 0;
  int wide = -1;
  for (std::size_t i = 0; i < fewest.samples.size(); ++i)
    if (fewest.samples[i].narrowest > widest)
      widest = fewest.samples[i].narrowest, wide = static_cast<int>(i);
  if (widest > 0 && widest < rule.need) {
    double taller = height_that_fits(height, widest, rule.need, kHeightMargin);
    // And for the core's magnets when the core, grown with it, would still be far too thin for
    // them (as the search's verdict names it).
    const double inset = rule.inset, core_width = rule.core_width;
    if (core_width > 0 && rule.magnet_core_width > 0 &&
        (core_width + 2 * inset) * taller / height - 2 * inset <
            kCoreTooThin * rule.magnet_core_width) {
      const double magnets = height_for_core(height, core_width, rule.magnet_core_width, inset);
      if (magnets <= 3000) taller = std::max(taller, magnets);
    }
    if (taller > rule.max_height * kCapSlack) return done(height, fewest, wide);  // not grown
    const double g = std::min(taller, rule.max_height) / height;
    const BedCount* at = &fewest;
    int best = wide;
    double least = 1e300;
    for (const BedCount& count : seen)
      for (std::size_t i = 0; i < count.samples.size(); ++i) {
        const BedSample& s = count.samples[i];
        if (s.narrowest * g >= rule.need && s.misfit < least)
          least = s.misfit, at = &count, best = static_cast<int>(i);
      }
    out.grown = std::min(taller, rule.max_height);
    return done(least * g <= kBedTolerance ? height : 0, *at, best);
  }
  // Wide enough at this height: lower, without the margins, to where a pattern is both; keep
  // it when one may be higher only within kBedTolerance; a verdict when none is at any height.
  for (const BedCount& count : seen) {
    if (fitted) break;
    int best = -1;
    const double scale = fitting_scale(count, rule.need, kBedFitMargin, std::min(1.0, core), &best);
    if (scale > 0 && lowered(scale) > 0 && lowered(scale) < height)
      return done(lowered(scale), count, best);
  }
  for (const BedCount& count : seen)
    if (fitting_scale(count, rule.need, kBedTolerance, 1e300) > 0)
      return done(height, count, least_misfit(count));
  return done(0, seen.front(), least_misfit(seen.front()));
}

}  // namespace sherd
