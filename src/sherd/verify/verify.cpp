#include "sherd/verify/verify.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "sherd/base/errors.h"
#include "sherd/fracture/spherical_polygon.h"
#include "sherd/mesh/measure.h"
#include "sherd/mesh/read_mesh.h"
#include "sherd/mesh/topology.h"

namespace sherd {
namespace {

// Distance from p to the planar wall {s a + t b : s, t >= 0} spanned from O by edge a-b.
double distance_to_wall(const Vec3& a, const Vec3& b, const Vec3& p) {
  Vec3 n = normalized(cross(a, b));
  Vec3 q = p - n * dot(p, n);  // projection into the wall's plane
  bool in_wedge = dot(cross(a, q), n) >= 0 && dot(cross(q, b), n) >= 0;
  if (in_wedge) return std::abs(dot(p, n));
  auto to_ray = [&](const Vec3& u) { return norm(p - u * std::max(0.0, dot(p, u))); };
  return std::min(to_ray(a), to_ray(b));
}

}  // namespace

bool VerifyReport::ok() const {
  return problems.empty() &&
         std::all_of(pieces.begin(), pieces.end(), [](const PieceCheck& p) { return p.ok(); });
}

double distance_outside_sector(const std::vector<Vec3>& outline, const PolygonLocator& locator,
                               const Vec3& p) {
  double r = norm(p);
  if (r < 1e-9) return 0;
  if (locator.contains(p / r)) return 0;
  double d = INFINITY;
  for (std::size_t i = 0; i < outline.size(); ++i)
    d = std::min(d, distance_to_wall(outline[i], outline[(i + 1) % outline.size()], p));
  return d;
}

PieceCheck check_piece(const PieceSpec& spec, const VerifyOptions& opt) {
  PieceCheck c;
  c.name = spec.name;
  if (!std::filesystem::exists(spec.stl)) {
    if (spec.holds_material)
      c.problems.push_back(fmt::format("{} is missing: run `sherd render`", spec.stl.string()));
    return c;
  }
  try {
    return check_piece_mesh(spec, read_mesh(spec.stl), opt);
  } catch (const InputError& e) {
    c.problems.push_back(e.what());
    return c;
  }
}

PieceCheck check_piece_mesh(const PieceSpec& spec, const TriMesh& mesh, const VerifyOptions& opt) {
  PieceCheck c;
  c.name = spec.name;
  c.present = true;
  TopologyReport t = analyze(mesh);
  c.triangles = t.triangles;
  c.components = t.components;
  c.closed = t.closed();
  c.oriented = t.consistently_oriented;
  c.volume = t.volume;
  c.box = bounding_box(mesh);
  if (t.components > 1) {
    for (const TriMesh& part : split_components(mesh))
      c.part_volumes.push_back(signed_volume(part));
    std::sort(c.part_volumes.rbegin(), c.part_volumes.rend());
  }
  if (!c.closed)
    c.problems.push_back(fmt::format("not closed: {} boundary and {} non-manifold edges",
                                     t.boundary_edges, t.non_manifold_edges));
  if (!c.oriented)
    c.problems.push_back(fmt::format("inconsistently oriented ({} edges)", t.misoriented_edges));
  if (t.volume <= 0)
    c.problems.push_back(fmt::format("volume {:.3g} mm³ is not positive", t.volume));
  if (t.flat_triangles > 0)
    c.problems.push_back(fmt::format(
        "{} zero-area triangle{} (corners on one line: slicers count their edges as non-manifold)",
        t.flat_triangles, t.flat_triangles == 1 ? "" : "s"));
  PolygonLocator locator(spec.outline);
  std::vector<PolygonLocator> also;
  for (const auto& o : spec.also_in) also.emplace_back(o);
  for (const auto& v : mesh.vertices) {
    double d = distance_outside_sector(spec.outline, locator, v);
    for (std::size_t k = 0; k < also.size() && d > opt.sector_tolerance; ++k)
      d = std::min(d, distance_outside_sector(spec.also_in[k], also[k], v));
    c.max_outside = std::max(c.max_outside, d);
  }
  if (c.max_outside > opt.sector_tolerance)
    c.problems.push_back(fmt::format("a vertex lies {:.3f} mm outside its sector (tolerance {} mm)",
                                     c.max_outside, opt.sector_tolerance));
  return c;
}

std::vector<std::string> gate_problems(const PieceCheck& check, const PieceShape& shape,
                                       int magnets_found, const PieceGates& gates) {
  std::vector<std::string> problems;
  if (!gates.printed || !check.present || check.triangles == 0) return problems;
  // Specks (below kSpeckVolume) are not pieces; a chip a child can hold and lose is.
  std::size_t parts_held = 0;
  for (double v : check.part_volumes) parts_held += v >= kSpeckVolume;
  if (parts_held > 1) {
    std::string parts;
    for (std::size_t i = 0; i < parts_held && i < 3; ++i)
      parts += fmt::format("{}{:.1f} cm³", i ? ", " : "", check.part_volumes[i] / 1000);
    if (parts_held > 3) parts += ", ...";
    problems.push_back(fmt::format(
        "in {} parts ({}): a loose part is lost; try another pattern.seed (or \"auto\")",
        parts_held, parts));
  }
  if (shape.size_across < gates.min_size_across)
    problems.push_back(
        fmt::format("{:.1f} mm across, less than search.min_size_across = {} mm: fewer "
                    "pattern.pieces or another pattern.seed",
                    shape.size_across, gates.min_size_across));
  else if (shape.width < gates.min_size_across)
    problems.push_back(
        fmt::format("a sliver, {:.1f} mm across its narrowest part, less than "
                    "search.min_size_across = {} mm: another pattern.seed (or \"auto\")",
                    shape.width, gates.min_size_across));
  if (shape.elongation > gates.max_elongation)
    problems.push_back(
        fmt::format("a sliver, {:.1f} times as long as a round piece of its area, more than "
                    "search.max_elongation = {}: another pattern.seed (or \"auto\")",
                    shape.elongation, gates.max_elongation));
  if (gates.needs_magnets && magnets_found < gates.k_min)
    problems.push_back(
        fmt::format("{} magnet hole{} found, magnets.k_min is {}: its inner face has no room; "
                    "another pattern.seed, or fewer pattern.pieces",
                    magnets_found, magnets_found == 1 ? "" : "s", gates.k_min));
  return problems;
}

VerifyReport verify_pieces(const std::vector<PieceSpec>& pieces, double shell_volume,
                           const VerifyOptions& opt) {
  std::vector<PieceCheck> checks;
  for (const auto& spec : pieces) checks.push_back(check_piece(spec, opt));
  return sum_up(pieces, std::move(checks), shell_volume, opt);
}

VerifyReport sum_up(const std::vector<PieceSpec>& pieces, std::vector<PieceCheck> checks,
                    double shell_volume, const VerifyOptions& opt) {
  VerifyReport r;
  r.shell_volume = shell_volume;
  for (std::size_t i = 0; i < pieces.size(); ++i) {
    const PieceSpec& spec = pieces[i];
    PieceCheck& c = checks.at(i);
    if (spec.holds_material && c.present && c.triangles == 0)
      c.problems.push_back("came back empty although its sector holds material");
    r.pieces_volume += c.volume + (c.present ? spec.removed_volume : 0);
    r.pieces.push_back(std::move(c));
  }
  r.relative_volume_error =
      shell_volume > 0 ? std::abs(r.pieces_volume - shell_volume) / shell_volume : 0;
  r.volume_checked = opt.check_volume_sum;
  if (opt.check_volume_sum && r.relative_volume_error > opt.volume_tolerance)
    r.problems.push_back(fmt::format(
        "pieces (with their holes) add up to {:.6g} mm³ but the shell holds {:.6g} mm³ ({:.3f} % "
        "apart, tolerance {:.3f} %)",
        r.pieces_volume, shell_volume, 100 * r.relative_volume_error, 100 * opt.volume_tolerance));
  return r;
}

nlohmann::json report_to_json(const VerifyReport& r) {
  using nlohmann::json;
  json pieces = json::array();
  for (const auto& c : r.pieces) {
    json box = c.present ? json{{"min", {c.box.min.x, c.box.min.y, c.box.min.z}},
                                {"max", {c.box.max.x, c.box.max.y, c.box.max.z}}}
                         : json(nullptr);
    pieces.push_back({{"name", c.name},
                      {"present", c.present},
                      {"triangles", c.triangles},
                      {"components", c.components},
                      {"closed", c.closed},
                      {"oriented", c.oriented},
                      {"volume_mm3", c.volume},
                      {"bounding_box", box},
                      {"max_outside_sector_mm", c.max_outside},
                      {"ok", c.ok()},
                      {"problems", c.problems}});
  }
  return {{"ok", r.ok()},
          {"shell_volume_mm3", r.shell_volume},
          {"pieces_volume_mm3", r.pieces_volume},
          {"relative_volume_error", r.relative_volume_error},
          {"volume_checked", r.volume_checked},
          {"problems", r.problems},
          {"pieces", pieces}};
}

}  // namespace sherd
