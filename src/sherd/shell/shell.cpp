#include "sherd/shell/shell.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <future>
#include <numbers>
#include <numeric>
#include <unordered_map>

#include "sherd/base/cancel.h"
#include "sherd/base/errors.h"
#include "sherd/mesh/measure.h"
#include "sherd/mesh/raycast.h"
#include "sherd/mesh/topology.h"
#include "sherd/mesh/winding.h"
#include "sherd/shell/decimate.h"
#include "sherd/shell/lod.h"
#include "sherd/shell/offset.h"
#include "sherd/shell/repair.h"

namespace sherd {
namespace {

// A solid beside the largest with more than this share of the volume is part of the artefact:
// not dropped silently (a speck of a scan's noise is far less).
constexpr double kSeparateShare = 0.05;

void check_options(const ShellOptions& opt) {
  if (!(opt.thickness > 0))
    throw ConfigError(
        fmt::format("shell.thickness is {} mm; it must be > 0 (default 10)", opt.thickness));
  if (!(opt.clearance >= 0))
    throw ConfigError(
        fmt::format("shell.clearance is {} mm; it must be >= 0 (default 0.5)", opt.clearance));
  if (!(opt.voxel >= 0) || opt.voxel > opt.thickness / 2)
    throw ConfigError(
        fmt::format("shell.voxel is {} mm; use 0 (auto) or a value in (0, thickness/2 = {}]",
                    opt.voxel, opt.thickness / 2));
  if (!(opt.simplify_error >= 0) || opt.simplify_error > opt.thickness / 10)
    throw ConfigError(fmt::format(
        "shell.simplify_error is {} mm; use 0 (off) or a value in (0, thickness/10 = {}]",
        opt.simplify_error, opt.thickness / 10));
  if (!(opt.offset_voxel >= 0) || opt.offset_voxel > opt.thickness / 2)
    throw ConfigError(
        fmt::format("the offsets' voxel is {} mm; it must be in (0, thickness/2 = {}]",
                    opt.offset_voxel, opt.thickness / 2));
  if (!(opt.adaptivity >= 0 && opt.adaptivity <= 1))
    throw ConfigError(fmt::format("shell.adaptivity is {}; it must be in [0, 1]", opt.adaptivity));
}

// Appends a fan over `loop` (boundary order) around a new centre vertex at `centre`.
void add_fan(TriMesh& mesh, const std::vector<std::uint32_t>& loop, Vec3 centre) {
  auto c = static_cast<std::uint32_t>(mesh.vertices.size());
  mesh.vertices.push_back(centre);
  for (std::size_t i = 0; i < loop.size(); ++i) {
    std::uint32_t a = loop[i], b = loop[(i + 1) % loop.size()];
    mesh.triangles.push_back({b, a, c});  // the scan uses a->b, the cap b->a
  }
}

// A fan over `loop` around its centroid.
void cap_loop(TriMesh& mesh, const std::vector<std::uint32_t>& loop) {
  Vec3 centre;
  for (std::uint32_t v : loop) centre += mesh.vertices[v];
  add_fan(mesh, loop, centre / static_cast<double>(loop.size()));
}

// The capped solid extended through the mouth by a prism of height h along the mouth normal.
TriMesh extend_through_mouth(const TriMesh& scan, const std::vector<std::uint32_t>& loop,
                             const MouthLoop& mouth, double h) {
  TriMesh out = scan;
  auto base = static_cast<std::uint32_t>(out.vertices.size());
  std::vector<std::uint32_t> lifted(loop.size());
  for (std::size_t i = 0; i < loop.size(); ++i) {
    lifted[i] = base + static_cast<std::uint32_t>(i);
    out.vertices.push_back(scan.vertices[loop[i]] + mouth.normal * h);
  }
  for (std::size_t i = 0; i < loop.size(); ++i) {
    std::size_t j = (i + 1) % loop.size();
    std::uint32_t a = loop[i], b = loop[j], a2 = lifted[i], b2 = lifted[j];
    out.triangles.push_back({b, a, a2});
    out.triangles.push_back({b, a2, b2});
  }
  add_fan(out, lifted, mouth.centre + mouth.normal * h);
  return out;
}

// Solid angle at O of the fan over `loop` around `centre`, whatever its orientation.
double fan_solid_angle(const TriMesh& mesh, const std::vector<std::uint32_t>& loop, Vec3 centre) {
  double total = 0;
  for (std::size_t i = 0; i < loop.size(); ++i)
    total += triangle_solid_angle(mesh.vertices[loop[i]],
                                  mesh.vertices[loop[(i + 1) % loop.size()]], centre);
  return std::abs(total);
}

// The part of the shell whose faces look towards O (the origin), turned to
// face away from it: the cavity's wall, oriented out of the cavity.
// The connected part of largest area.
TriMesh widest_part(const TriMesh& mesh) {
  std::vector<TriMesh> parts = split_components(mesh);
  std::size_t best = 0;
  double best_area = -1;
  for (std::size_t i = 0; i < parts.size(); ++i)
    if (double a = surface_area(parts[i]); a > best_area) best_area = a, best = i;
  return std::move(parts[best]);
}

TriMesh faces_towards_origin(const TriMesh& shell) {
  TriMesh facing;
  facing.vertices = shell.vertices;
  for (const auto& t : shell.triangles) {
    const Vec3 &a = shell.vertices[t[0]], &b = shell.vertices[t[1]], &c = shell.vertices[t[2]];
    if (dot(cross(b - a, c - a), a + b + c) < 0) facing.triangles.push_back({t[0], t[2], t[1]});
  }
  return facing;
}

}  // namespace

MouthLoop describe_mouth(const TriMesh& mesh, const std::vector<std::uint32_t>& loop) {
  MouthLoop m;
  for (std::uint32_t v : loop) {
    m.points.push_back(mesh.vertices[v]);
    m.centre += mesh.vertices[v];
  }
  m.centre = m.centre / static_cast<double>(loop.size());
  Vec3 n;
  for (std::size_t i = 0; i < loop.size(); ++i) {
    Vec3 a = mesh.vertices[loop[i]] - m.centre,
         b = mesh.vertices[loop[(i + 1) % loop.size()]] - m.centre;
    n += cross(b, a);  // the cap's winding, so the normal points out of the solid
  }
  if (norm(n) == 0)
    throw GeometryError(
        "the scan's open boundary loop (the mouth) is degenerate: it encloses no area");
  m.normal = normalized(n);
  // The winding says "out" only where the scan around the loop is oriented as the rest: a scan
  // of mixed orientation can wind its mouth the other way round (a range scan of a figure, its
  // mouth a hole in its side), and a normal into the solid clips the whole core away. The
  // solid lies behind its mouth: most of the scan is on the side the normal does not face.
  std::size_t ahead = 0;
  for (const Vec3& p : mesh.vertices) ahead += dot(p - m.centre, m.normal) > 0;
  if (2 * ahead > mesh.vertices.size()) m.normal = -m.normal;
  for (const Vec3& p : m.points) m.radius = std::max(m.radius, distance(p, m.centre));
  return m;
}

TriMesh largest_part(const TriMesh& mesh) {
  auto parts = split_components(mesh);
  if (parts.size() <= 1) return mesh;
  std::size_t best = 0;
  double best_volume = -1;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    double v = signed_volume(parts[i]);
    if (v > best_volume) best_volume = v, best = i;
  }
  return parts[best];
}

std::optional<ShellSurfaces> cavity_core_surfaces(const TriMesh& shell, double clearance,
                                                  double voxel) {
  // A cavity lies outside every part: where parts overlap (winding number 2) is material.
  if (WindingNumber(shell)(Vec3{}) >= 0.5) return std::nullopt;
  TriMesh facing = faces_towards_origin(shell);
  if (facing.triangles.empty()) return std::nullopt;
  TriMesh wall = widest_part(facing);
  if (analyze(wall).non_manifold_edges > 0) return std::nullopt;
  // The longest open loop is the mouth; shorter ones are where the split by
  // facing frayed (at a rim or a crease): capped.
  auto loops = boundary_loops(wall);
  std::sort(loops.begin(), loops.end(),
            [&](const auto& a, const auto& b) { return a.size() > b.size(); });
  ShellSurfaces out;
  out.voxel = voxel;
  out.outer = shell;
  TriMesh solid = wall;
  for (std::size_t i = 1; i < loops.size(); ++i) cap_loop(solid, loops[i]);
  if (!loops.empty()) {
    TriMesh capped = solid;
    out.mouth = describe_mouth(solid, loops[0]);
    add_fan(capped, loops[0], out.mouth->centre);
    if (signed_volume(capped) <= 0 || !is_inside(build_bvh(capped), Vec3{})) return std::nullopt;
    // A vessel's mouth is a small part of what O sees (the urn's: 5 %); an
    // arch or a bowl seen from below is mostly open.
    if (fan_solid_angle(solid, loops[0], out.mouth->centre) > std::numbers::pi) return std::nullopt;
    solid = extend_through_mouth(solid, loops[0], *out.mouth, clearance + 4 * voxel);
  } else if (signed_volume(solid) <= 0 || !is_inside(build_bvh(solid), Vec3{})) {
    return std::nullopt;  // not a cavity around O
  }
  // Uniform quads a voxel wide are ten times more triangles than a smooth
  // surface needs; OpenVDB's adaptive meshing merges flat regions and stays
  // closed (an edge-collapse simplifier left non-manifold edges here).
  LevelSetOffsets sets = level_set_offsets(solid, voxel, {clearance}, 0.5);
  out.deepest = sets.deepest;
  out.core = largest_part(sets.surfaces[0]);
  if (out.core.triangles.empty()) return std::nullopt;
  return out;
}

std::optional<TriMesh> outer_side(const TriMesh& shell) {
  // The inner face is what O sees: a face looking towards O behind another (a handle's side
  // facing the body, the underside of a foot ring fused to it) is the outer side's.
  const Bvh bvh = build_bvh(shell);
  TriMesh away;
  away.vertices = shell.vertices;
  for (const auto& t : shell.triangles) {
    const Vec3 &a = shell.vertices[t[0]], &b = shell.vertices[t[1]], &c = shell.vertices[t[2]];
    const Vec3 centroid = (a + b + c) / 3.0;
    const double d = norm(centroid);
    const bool away_from_o = dot(cross(b - a, c - a), centroid) > 0;
    if (away_from_o || (d > 0 && first_hit(bvh, Vec3{}, centroid / d) < d * (1 - 1e-4)))
      away.triangles.push_back(t);
  }
  if (away.triangles.empty()) return std::nullopt;
  TriMesh side = widest_part(away);
  auto loops = boundary_loops(side);
  if (loops.empty()) return std::nullopt;
  auto length = [&](const std::vector<std::uint32_t>& loop) {
    double l = 0;
    for (std::size_t i = 0; i < loop.size(); ++i)
      l += norm(side.vertices[loop[(i + 1) % loop.size()]] - side.vertices[loop[i]]);
    return l;
  };
  std::sort(loops.begin(), loops.end(),
            [&](const auto& a, const auto& b) { return length(a) > length(b); });
  for (std::size_t i = 1; i < loops.size(); ++i) cap_loop(side, loops[i]);
  TriMesh capped = side;
  add_fan(capped, loops[0], describe_mouth(side, loops[0]).centre);
  if (signed_volume(capped) <= 0 || !is_inside(build_bvh(capped), Vec3{})) return std::nullopt;
  return side;
}

std::vector<std::vector<std::uint32_t>> boundary_loops(const TriMesh& mesh) {
  std::unordered_map<std::uint64_t, int> uses;
  auto key = [](std::uint32_t a, std::uint32_t b) {
    return (static_cast<std::uint64_t>(std::min(a, b)) << 32) | std::max(a, b);
  };
  for (const auto& t : mesh.triangles)
    for (int k = 0; k < 3; ++k) ++uses[key(t[k], t[(k + 1) % 3])];
  std::unordered_multimap<std::uint32_t, std::uint32_t> next;
  for (const auto& t : mesh.triangles)
    for (int k = 0; k < 3; ++k)
      if (uses[key(t[k], t[(k + 1) % 3])] == 1) next.emplace(t[k], t[(k + 1) % 3]);
  std::vector<std::vector<std::uint32_t>> loops;
  while (!next.empty()) {
    std::vector<std::uint32_t> loop;
    std::uint32_t start = next.begin()->first, v = start;
    while (true) {
      auto it = next.find(v);
      if (it == next.end()) break;  // an open chain at a non-manifold vertex: stop here
      loop.push_back(v);
      v = it->second;
      next.erase(it);
      if (v == start) break;
    }
    if (loop.size() >= 3) loops.push_back(std::move(loop));
  }
  return loops;
}

TriMesh capped_copy(const TriMesh& mesh) {
  TriMesh out = mesh;
  for (const auto& loop : boundary_loops(mesh)) cap_loop(out, loop);
  return out;
}

double shell_voxel(double diagonal, const ShellOptions& opt) {
  if (opt.voxel > 0) return opt.voxel;
  return std::max(std::min(opt.thickness / 10, diagonal / 150), diagonal / 1500);
}

double shell_voxel(const TriMesh& scan_outer, const ShellOptions& opt) {
  return shell_voxel(norm(bounding_box(scan_outer).size()), opt);
}

namespace {

// The level sets simplified within opt.simplify_error (the outer one too when it is a level set).
// Side by side: they are independent.
void simplify_surfaces(ShellSurfaces& out, const ShellOptions& opt) {
  auto simplify = [&](TriMesh* m) {
    return std::async(std::launch::async,
                      [m, e = opt.simplify_error] { *m = simplify_closed(*m, e); });
  };
  std::vector<std::future<void>> jobs;
  jobs.push_back(simplify(&out.core));
  if (out.by_winding_number) jobs.push_back(simplify(&out.outer));
  out.inner = simplify_closed(out.inner, opt.simplify_error);
  for (auto& j : jobs) j.get();
}

// The winding-number surfaces: the outer one from `capped` (the scan, its
// mouth closed by a fan), the offsets from the closed surface of `extended`
// (the scan extended through its mouth; the same soup when it has none).
ShellSurfaces winding_surfaces(const TriMesh& capped, const TriMesh& extended,
                               const ShellOptions& opt, const std::optional<MouthLoop>& mouth) {
  check_options(opt);
  ShellSurfaces out;
  out.voxel = shell_voxel(capped, opt);
  out.by_winding_number = true;
  out.mouth = mouth;
  const double t = opt.thickness, tc = opt.thickness + opt.clearance;
  // The winding number tells the closed surface; the offsets are measured
  // from it, not from the soup's triangles inside the solid.
  auto closed_surface = [&](const TriMesh& soup) {
    std::vector<TriMesh> parts =
        split_components(winding_level_set_offsets(soup, out.voxel, {0}, 0).surfaces[0]);
    if (parts.empty())
      throw GeometryError(
          "the scan encloses nothing, even by its winding number: it is not a closed surface");
    std::vector<double> volume;
    for (const TriMesh& p : parts) volume.push_back(signed_volume(p));
    std::vector<std::size_t> order(parts.size());
    std::iota(order.begin(), order.end(), std::size_t{0});
    std::sort(order.begin(), order.end(),
              [&](std::size_t a, std::size_t b) { return volume[a] > volume[b]; });
    double total = 0;
    for (double v : volume) total += std::max(0.0, v);
    // A second solid of some size is part of the artefact (a figure on a plinth it does not
    // touch, two halves that meet at a point): one puzzle cannot hold both.
    if (parts.size() > 1 && volume[order[1]] > kSeparateShare * total)
      throw GeometryError(fmt::format(
          "the scan is {} separate solids (the largest {:.0f} % of the volume, the next {:.0f} "
          "%), and a puzzle is one: join them in a mesh editor (they touch at a point or not at "
          "all), or delete all but one (repair.min_largest_share = 0 keeps the largest part)",
          parts.size(), 100 * volume[order[0]] / total, 100 * volume[order[1]] / total));
    return std::move(parts[order[0]]);
  };
  out.outer = closed_surface(capped);
  const TriMesh solid = mouth ? closed_surface(extended) : out.outer;
  LevelSetOffsets sets = level_set_offsets(solid, out.voxel, {t, tc}, opt.adaptivity);
  out.deepest = sets.deepest;
  out.inner = std::move(sets.surfaces[0]);
  out.core = std::move(sets.surfaces[1]);
  if (out.core.triangles.empty())
    throw GeometryError(
        fmt::format("the scan encloses no solid {} mm deep, even by its winding number: too thin "
                    "for a {} mm shell and a core",
                    tc, t));
  if (opt.keep_largest_cavity) {
    out.inner = largest_part(out.inner);
    out.core = largest_part(out.core);
  }
  simplify_surfaces(out, opt);
  return out;
}

}  // namespace

ShellSurfaces winding_shell_surfaces(const TriMesh& soup, const ShellOptions& opt) {
  return winding_surfaces(soup, soup, opt, std::nullopt);
}

namespace {

// The winding-number surfaces of `repaired`, or of `as_scanned` when that gives a
// deeper solid; the first error when neither encloses a solid.
ShellSurfaces deeper_winding_surfaces(const TriMesh& repaired, const TriMesh* as_scanned,
                                      const ShellOptions& opt) {
  std::optional<ShellSurfaces> best;
  std::optional<GeometryError> first_error;
  for (const TriMesh* soup : {&repaired, as_scanned}) {
    if (!soup) continue;
    try {
      ShellSurfaces s = winding_shell_surfaces(*soup, opt);
      if (!best || s.deepest > best->deepest) best = std::move(s);
    } catch (const GeometryError& e) {
      if (!first_error) first_error = e;
    }
    cancel::throw_if_cancelled("prepare");
  }
  if (!best) throw *first_error;
  return std::move(*best);
}

}  // namespace

bool goes_by_winding_number(const TriMesh& scan_outer, const ShellOptions& opt) {
  return opt.by_winding_number || analyze(scan_outer).non_manifold_edges > 0;
}

ShellSurfaces make_shell_surfaces(const TriMesh& scan_outer, const ShellOptions& opt,
                                  const TriMesh* as_scanned) {
  check_options(opt);
  TopologyReport topo = analyze(scan_outer);
  auto loops = boundary_loops(scan_outer);
  // A soup that is no clean manifold (non-manifold edges the repair left): inside and
  // outside by its winding number instead, which needs no manifold. The longest loop stays
  // open as the mouth when it looks like one; every other loop (what the repair could not
  // fill cleanly) is capped.
  if (topo.non_manifold_edges > 0 || opt.by_winding_number) {
    auto length = [&](const std::vector<std::uint32_t>& loop) {
      double len = 0;
      for (std::size_t i = 0; i < loop.size(); ++i)
        len += distance(scan_outer.vertices[loop[i]],
                        scan_outer.vertices[loop[(i + 1) % loop.size()]]);
      return len;
    };
    std::sort(loops.begin(), loops.end(),
              [&](const auto& a, const auto& b) { return length(a) > length(b); });
    const Vec3 size = bounding_box(scan_outer).size();
    const bool has_mouth =
        !loops.empty() && mouth_like(scan_outer, loops[0], std::max({size.x, size.y, size.z}));
    TriMesh soup = scan_outer;
    for (std::size_t i = has_mouth ? 1 : 0; i < loops.size(); ++i) cap_loop(soup, loops[i]);
    if (!has_mouth) return deeper_winding_surfaces(soup, as_scanned, opt);
    const MouthLoop mouth = describe_mouth(soup, loops[0]);
    TriMesh capped = soup;
    add_fan(capped, loops[0], mouth.centre);
    const double reach = opt.thickness + opt.clearance + 4 * shell_voxel(soup, opt);
    return winding_surfaces(capped, extend_through_mouth(soup, loops[0], mouth, reach), opt, mouth);
  }
  if (loops.size() > 1)
    throw GeometryError(fmt::format(
        "the scan has {} open boundary loops; only one (the mouth) may stay open: fill the others "
        "(raise repair.max_hole_size) or close them in a mesh editor",
        loops.size()));

  ShellSurfaces out;
  out.voxel = opt.offset_voxel > 0 ? opt.offset_voxel : shell_voxel(scan_outer, opt);
  const double t = opt.thickness, tc = opt.thickness + opt.clearance;
  out.outer = scan_outer;
  TriMesh solid = scan_outer;
  if (loops.size() == 1) {
    out.mouth = describe_mouth(scan_outer, loops[0]);
    add_fan(out.outer, loops[0], out.mouth->centre);
    solid = extend_through_mouth(scan_outer, loops[0], *out.mouth, tc + 4 * out.voxel);
  }
  if (signed_volume(out.outer) <= 0)
    throw GeometryError(
        "the scan encloses no volume (a flat or inside-out surface that sherd's repair could not "
        "orient); check it in a mesh editor");

  cancel::throw_if_cancelled("prepare");
  LevelSetOffsets sets = level_set_offsets(solid, out.voxel, {t, tc}, opt.adaptivity);
  cancel::throw_if_cancelled("prepare");
  out.deepest = sets.deepest;
  out.inner = std::move(sets.surfaces[0]);
  out.core = std::move(sets.surfaces[1]);
  if (out.core.triangles.empty() || (!sets.deepest_capped && sets.deepest < tc + out.voxel)) {
    // A closed scan may be thick after all: when its surface leaks
    // (self-intersections, overlapping parts), OpenVDB's flood fill reaches
    // its inside from outside. Its winding number knows better.
    if (!out.mouth) {
      try {
        ShellSurfaces w = winding_shell_surfaces(scan_outer, opt);
        if (w.deepest > sets.deepest + out.voxel) return w;
      } catch (const GeometryError&) {
      }
    }
    double largest = std::floor((sets.deepest - opt.clearance - out.voxel) * 10) / 10;
    if (largest < 2)  // no puzzle has a 2 mm shell: say what the scan is
      throw GeometryError(
          fmt::format("the scan is a thin surface, at most {:.1f} mm thick (a thin-walled shell or "
                      "a relief), too thin for a "
                      "{} mm shell and a core: it needs a scan of the closed solid",
                      2 * sets.deepest, t));
    throw GeometryError(
        fmt::format("shell.thickness {} mm is too large for this model: its deepest interior point "
                    "is {:.1f} mm "
                    "from the surface; use shell.thickness <= {:.1f} (with clearance {} mm)",
                    t, sets.deepest, largest, opt.clearance));
  }
  if (opt.keep_largest_cavity) {
    out.inner = largest_part(out.inner);
    out.core = largest_part(out.core);
  }
  cancel::throw_if_cancelled("prepare");
  simplify_surfaces(out, opt);
  return out;
}

}  // namespace sherd
