#include "sherd/fracture/sphere.h"

#include <array>
#include <cmath>
#include <limits>
#include <numbers>

namespace sherd {
namespace {

constexpr double kFourPi = 4.0 * std::numbers::pi;

// A fan apex for the polygon area: the candidate direction farthest from the
// antipode of every vertex, so that no fan triangle has antipodal corners.
Vec3 fan_apex(const std::vector<Vec3>& outline) {
  Vec3 sum{};
  for (const Vec3& v : outline) sum += v;
  const std::array<Vec3, 9> fixed = {
      Vec3{1, 0, 0},         Vec3{0, 1, 0},           Vec3{0, 0, 1},
      Vec3{-1, 0, 0},        Vec3{0, -1, 0},          Vec3{0, 0, -1},
      Vec3{0.48, 0.6, 0.64}, Vec3{-0.6, 0.64, -0.48}, Vec3{0.64, -0.48, -0.6}};
  Vec3 best = normalized(sum);
  double best_score = -1;
  if (norm(sum) > 1e-6) {
    best_score = std::numeric_limits<double>::max();
    for (const Vec3& v : outline) best_score = std::min(best_score, squared_norm(best + v));
  }
  for (const Vec3& c : fixed) {
    double score = std::numeric_limits<double>::max();
    for (const Vec3& v : outline) score = std::min(score, squared_norm(c + v));
    if (score > best_score) {
      best_score = score;
      best = c;
    }
  }
  return best;
}

}  // namespace

double arc_length(const Vec3& a, const Vec3& b) { return std::atan2(norm(cross(a, b)), dot(a, b)); }

double spherical_triangle_area(const Vec3& a, const Vec3& b, const Vec3& c) {
  const double num = dot(a, cross(b, c));
  const double den = 1.0 + dot(a, b) + dot(b, c) + dot(c, a);
  return 2.0 * std::atan2(num, den);
}

double spherical_polygon_area(const std::vector<Vec3>& outline) {
  if (outline.size() < 3) return 0.0;
  // Signed fan from an apex off the polygon: the sum is the enclosed area
  // modulo 4 pi whatever the apex, which also covers polygons larger than a
  // hemisphere.
  const Vec3 apex = fan_apex(outline);
  double total = 0;
  for (std::size_t i = 0; i < outline.size(); ++i) {
    const Vec3& a = outline[i];
    const Vec3& b = outline[(i + 1) % outline.size()];
    total += spherical_triangle_area(apex, a, b);
  }
  double area = std::fmod(total, kFourPi);
  if (area < 0) area += kFourPi;
  if (area >= kFourPi) area -= kFourPi;
  return area;
}

bool convex_polygon_contains(const std::vector<Vec3>& outline, const Vec3& p, double tol) {
  if (outline.size() < 3) return false;
  for (std::size_t i = 0; i < outline.size(); ++i) {
    const Vec3 n = cross(outline[i], outline[(i + 1) % outline.size()]);
    const double len = norm(n);
    if (len < 1e-300) continue;  // a zero-length edge constrains nothing
    if (dot(n, p) / len < -tol) return false;
  }
  return true;
}

Mat3 rotation_from_euler_degrees(const Vec3& degrees) {
  const double k = std::numbers::pi / 180.0;
  const double cx = std::cos(degrees.x * k), sx = std::sin(degrees.x * k);
  const double cy = std::cos(degrees.y * k), sy = std::sin(degrees.y * k);
  const double cz = std::cos(degrees.z * k), sz = std::sin(degrees.z * k);
  Mat3 rx, ry, rz;
  rx.m[1][1] = cx, rx.m[1][2] = -sx, rx.m[2][1] = sx, rx.m[2][2] = cx;
  ry.m[0][0] = cy, ry.m[0][2] = sy, ry.m[2][0] = -sy, ry.m[2][2] = cy;
  rz.m[0][0] = cz, rz.m[0][1] = -sz, rz.m[1][0] = sz, rz.m[1][1] = cz;
  return rz * (ry * rx);
}

}  // namespace sherd
