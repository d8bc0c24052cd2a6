#include "sherd/puzzle/plan.h"

#include <fmt/format.h>

#include <algorithm>
#include <optional>

#include "sherd/base/errors.h"
#include "sherd/base/parallel.h"
#include "sherd/fracture/spherical_polygon.h"
#include "sherd/mesh/raycast.h"
#include "sherd/puzzle/base.h"
#include "sherd/puzzle/engrave.h"
#include "sherd/puzzle/magnet_plan.h"

namespace sherd {
namespace {

using nlohmann::json;

// Directions spread over the fragment: its site and points in every cap
// triangle (the cap triangulation covers the fragment with small triangles).
std::vector<Vec3> sample_directions(const Fragment& f, const SectorGeometry& g) {
  std::vector<Vec3> dirs{f.site};
  for (const auto& t : g.cap_triangles) {
    const Vec3 &a = g.cap_directions[t[0]], &b = g.cap_directions[t[1]],
               &c = g.cap_directions[t[2]];
    dirs.push_back(normalized(a + b + c));
    dirs.push_back(normalized(a * 4 + b + c));
    dirs.push_back(normalized(a + b * 4 + c));
    dirs.push_back(normalized(a + b + c * 4));
  }
  return dirs;
}

// Rays miss material that lies between them (a rim seen edge-on, a thin
// handle): a sector also holds material when a shell vertex beyond r_near
// lies in it. Each vertex is looked up in the fragment of the nearest site
// first (for a Voronoi pattern, always the right one), then in all.
void mark_sectors_with_vertices(const TriMesh& shell, const Pattern& pattern, Plan& plan) {
  std::vector<PolygonLocator> locators;
  for (const auto& f : pattern.fragments) locators.emplace_back(f.outline);
  const std::size_t stride = std::max<std::size_t>(1, shell.vertices.size() / 200000);
  for (std::size_t v = 0; v < shell.vertices.size(); v += stride) {
    const Vec3& p = shell.vertices[v];
    const double r = norm(p);
    if (r <= plan.r_near) continue;
    const Vec3 d = p / r;
    std::size_t nearest = 0;
    for (std::size_t i = 1; i < pattern.fragments.size(); ++i)
      if (dot(pattern.fragments[i].site, d) > dot(pattern.fragments[nearest].site, d)) nearest = i;
    if (plan.pieces[nearest].holds_material && locators[nearest].contains(d)) continue;
    for (std::size_t i = 0; i < locators.size(); ++i)
      if ((i == nearest || !plan.pieces[i].holds_material) && locators[i].contains(d)) {
        plan.pieces[i].holds_material = true;
        break;
      }
  }
}

// Magnets, base pieces and engraved numbers (paper sections 4.4 and 4.6).
void plan_finishing(const PlanOptions& o, const Pattern& pattern, const Bvh& shell,
                    const TriMesh* core, Plan& plan) {
  std::vector<int> base = pick_base_pieces(pattern, o.base);
  for (int i : base) plan.pieces[static_cast<std::size_t>(i)].base = true;
  const MagnetOptions& opt = o.magnet;
  // A magnet hole in a piece with no core hole to meet holds nothing.
  if (o.magnets && core) {
    std::vector<std::vector<Vec3>> outlines;
    std::vector<bool> holds;
    for (const auto& p : plan.pieces)
      outlines.push_back(p.outline), holds.push_back(p.holds_material);
    std::optional<Bvh> core_bvh;
    if (core) core_bvh = build_bvh(*core);
    std::vector<Vec3> points;
    if (!o.magnet_points_file.empty()) points = read_magnet_points(o.magnet_points_file);
    MagnetPlan mp = plan_magnets(outlines, holds, base, shell, core_bvh ? &*core_bvh : nullptr, opt,
                                 plan.kerf, o.magnet_points_file.empty() ? nullptr : &points);
    for (std::size_t i = 0; i < plan.pieces.size(); ++i) plan.pieces[i].magnets = mp.pieces[i];
  }
  if (!o.engrave) return;
  parallel_for(plan.pieces.size(), 0, [&](std::size_t i) {
    PlannedPiece& p = plan.pieces[i];
    if (!p.holds_material) return;
    // Smaller digits where the magnets leave too little room for the usual 7 mm.
    std::optional<Engraving> e;
    for (double height : {7.0, 5.0, 4.0}) {
      EngraveOptions eo;
      eo.height = height;
      eo.stroke = std::min(eo.stroke, height / 6);
      eo.shell_reach =
          plan.artefact_radius;  // the farthest shell vertex from O, found by make_plan
      if ((e = engrave_number(p.index + 1, p.outline, shell, piece_holes(p.magnets, opt), plan.kerf,
                              eo)))
        break;
    }
    if (!e) return;  // no room: the manifest says so (engraved: false)
    p.engraving = e->solids;
    p.engraving_centre = e->centre;
    p.engraving_radius = e->radius;
  });
}

// Closed meshes as [{"vertices": [[x, y, z], ...], "triangles": [[a, b, c], ...]}, ...].
json solids_json(const std::vector<TriMesh>& solids) {
  json out = json::array();
  for (const TriMesh& m : solids) {
    json v = json::array(), t = json::array();
    for (const Vec3& p : m.vertices) v.push_back(vec_json(p));
    for (const auto& tri : m.triangles) t.push_back({tri[0], tri[1], tri[2]});
    out.push_back({{"vertices", v}, {"triangles", t}});
  }
  return out;
}

std::vector<TriMesh> json_solids(const json& j) {
  std::vector<TriMesh> out;
  for (const auto& sj : j) {
    TriMesh m;
    for (const auto& v : sj.at("vertices")) m.vertices.push_back(json_vec(v));
    for (const auto& t : sj.at("triangles"))
      m.triangles.push_back({t.at(0).get<std::uint32_t>(), t.at(1).get<std::uint32_t>(),
                             t.at(2).get<std::uint32_t>()});
    out.push_back(std::move(m));
  }
  return out;
}

}  // namespace

Plan make_plan(const PlanOptions& o, const TriMesh& shell, const Pattern& pattern,
               const TriMesh* core) {
  Plan plan;
  plan.pattern_kind = pattern.kind;
  plan.seed = pattern.seed;
  plan.kerf = o.kerf;
  Bvh bvh = build_bvh(shell);
  for (const auto& v : shell.vertices)
    plan.artefact_radius = std::max(plan.artefact_radius, norm(v));

  const Vec3 origin{};
  if (o.r_near) {
    plan.r_near = *o.r_near;
  } else {
    // Inside the material the pieces meet at O: keep the hole at the apex negligible.
    plan.r_near =
        is_inside(bvh, origin) ? 0.05 : std::max(0.05, 0.5 * distance_to_surface(bvh, origin));
  }
  if (plan.r_near >= plan.artefact_radius)
    throw ConfigError(
        fmt::format("sector.near = {} mm lies beyond the artefact (radius {:.1f} mm): use a "
                    "smaller value or \"auto\"",
                    plan.r_near, plan.artefact_radius));

  SectorOptions opt;
  opt.r_near = plan.r_near;
  opt.r_far = 2 * plan.artefact_radius + 1;  // replaced below by one radius that suits every sector
  opt.kerf = plan.kerf;
  opt.max_cap_edge_deg = o.cap_edge_deg;
  double r_far = 0;
  for (std::size_t i = 0; i < pattern.fragments.size(); ++i) {
    const Fragment& f = pattern.fragments[i];
    PlannedPiece piece;
    piece.name = piece_name(static_cast<int>(i), static_cast<int>(pattern.fragments.size()));
    piece.index = static_cast<int>(i);
    piece.outline = f.outline;
    piece.sector = sector_geometry(f.outline, opt);
    r_far = std::max(r_far, far_radius_for(piece.sector, plan.artefact_radius * 1.001 + 1.0));
    for (const Vec3& d : sample_directions(f, piece.sector)) {
      ++piece.rays;
      auto hits = ray_hits(bvh, origin, d);
      if (std::any_of(hits.begin(), hits.end(), [&](double t) { return t > plan.r_near; }))
        ++piece.rays_hit;
    }
    piece.holds_material = piece.rays_hit > 0;
    plan.pieces.push_back(std::move(piece));
  }
  mark_sectors_with_vertices(shell, pattern, plan);
  plan.r_far = o.r_far ? *o.r_far : r_far;
  if (plan.r_far < r_far)
    throw ConfigError(fmt::format(
        "sector.far = {} mm does not reach beyond the artefact: use at least {:.1f} mm or \"auto\"",
        plan.r_far, r_far));
  for (auto& p : plan.pieces) p.sector.r_far = plan.r_far;
  plan_finishing(o, pattern, bvh, core, plan);
  bool any_empty = std::any_of(plan.pieces.begin(), plan.pieces.end(),
                               [](const PlannedPiece& p) { return !p.holds_material; });
  if (any_empty) plan.suggested_centre = farthest_interior_point(shell, bvh);
  return plan;
}

json plan_to_json(const Plan& plan) {
  json handovers = json::array();
  for (const auto& h : plan.handovers) {
    json boxes = json::array();
    for (const auto& b : h.boxes) {
      json outline = json::array();
      for (const auto& v : b.outline) outline.push_back(vec_json(v));
      boxes.push_back({{"outline", outline}, {"r0", b.r0}, {"r1", b.r1}});
    }
    json hj = {{"from", plan.pieces.at(h.from).name},
               {"to", plan.pieces.at(h.to).name},
               {"boxes", boxes},
               {"volume", h.volume}};
    if (!h.region.empty()) hj["region"] = h.region;
    handovers.push_back(std::move(hj));
  }
  json pieces = json::array();
  for (const auto& p : plan.pieces) {
    json dirs = json::array(), tris = json::array(), outline = json::array();
    for (const auto& v : p.outline) outline.push_back(vec_json(v));
    for (const auto& v : p.sector.cap_directions) dirs.push_back(vec_json(v));
    for (const auto& t : p.sector.cap_triangles) tris.push_back({t[0], t[1], t[2]});
    pieces.push_back({{"name", p.name},
                      {"index", p.index},
                      {"holds_material", p.holds_material},
                      {"rays", p.rays},
                      {"rays_hit", p.rays_hit},
                      {"outline", outline},
                      {"cap_directions", dirs},
                      {"cap_triangles", tris},
                      {"base", p.base},
                      {"magnets", placement_to_json(p.magnets)},
                      {"engraving", solids_json(p.engraving)},
                      {"engraving_centre", vec_json(p.engraving_centre)},
                      {"engraving_radius", p.engraving_radius}});
  }
  return {{"pattern_kind", plan.pattern_kind},
          {"seed", plan.seed},
          {"r_near", plan.r_near},
          {"r_far", plan.r_far},
          {"kerf", plan.kerf},
          {"artefact_radius", plan.artefact_radius},
          {"suggested_centre", vec_json(plan.suggested_centre)},
          {"pieces", pieces},
          {"handovers", handovers}};
}

Plan plan_from_json(const json& j, const std::string& source) {
  try {
    Plan plan;
    plan.pattern_kind = j.at("pattern_kind").get<std::string>();
    plan.seed = j.at("seed").get<std::uint64_t>();
    plan.r_near = j.at("r_near").get<double>();
    plan.r_far = j.at("r_far").get<double>();
    plan.kerf = j.at("kerf").get<double>();
    plan.artefact_radius = j.at("artefact_radius").get<double>();
    plan.suggested_centre = json_vec(j.at("suggested_centre"));
    for (const auto& pj : j.at("pieces")) {
      PlannedPiece p;
      p.name = pj.at("name").get<std::string>();
      p.index = pj.at("index").get<int>();
      p.holds_material = pj.at("holds_material").get<bool>();
      p.rays = pj.at("rays").get<int>();
      p.rays_hit = pj.at("rays_hit").get<int>();
      for (const auto& v : pj.at("outline")) p.outline.push_back(json_vec(v));
      for (const auto& v : pj.at("cap_directions")) p.sector.cap_directions.push_back(json_vec(v));
      for (const auto& t : pj.at("cap_triangles"))
        p.sector.cap_triangles.push_back(
            {t.at(0).get<int>(), t.at(1).get<int>(), t.at(2).get<int>()});
      p.sector.outline_size = static_cast<int>(p.outline.size());
      p.base = pj.at("base").get<bool>();
      p.magnets = placement_from_json(pj.at("magnets"), source);
      p.engraving = json_solids(pj.at("engraving"));
      p.engraving_centre = json_vec(pj.at("engraving_centre"));
      p.engraving_radius = pj.at("engraving_radius").get<double>();
      p.sector.r_near = plan.r_near;
      p.sector.r_far = plan.r_far;
      plan.pieces.push_back(std::move(p));
    }
    auto piece_index = [&](const std::string& name) {
      for (std::size_t i = 0; i < plan.pieces.size(); ++i)
        if (plan.pieces[i].name == name) return static_cast<int>(i);
      throw InputError(
          fmt::format("{}: handovers name {}, which is not a piece of the plan; run "
                      "`sherd plan` again",
                      source, name));
    };
    for (const auto& hj : j.value("handovers", json::array())) {
      Handover h;
      h.from = piece_index(hj.at("from").get<std::string>());
      h.to = piece_index(hj.at("to").get<std::string>());
      for (const auto& bj : hj.at("boxes")) {
        HandoverBox b;
        for (const auto& v : bj.at("outline")) b.outline.push_back(json_vec(v));
        b.r0 = bj.at("r0").get<double>();
        b.r1 = bj.at("r1").get<double>();
        h.boxes.push_back(std::move(b));
      }
      h.volume = hj.value("volume", 0.0);
      h.region = hj.value("region", std::string());
      plan.handovers.push_back(std::move(h));
    }
    return plan;
  } catch (const json::exception& e) {
    throw InputError(fmt::format(
        "{}: not a plan written by `sherd plan` ({}); run `sherd plan` again", source, e.what()));
  }
}

}  // namespace sherd
