// `sherd verify`: checks every STL and writes manifest.json.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <map>
#include <optional>
#include <sstream>

#include "sherd/base/cancel.h"
#include "sherd/base/checksum.h"
#include "sherd/fracture/pattern_io.h"
#include "sherd/mesh/read_mesh.h"
#include "sherd/pipeline/options.h"
#include "sherd/pipeline/stage_util.h"
#include "sherd/report/assembly_svg.h"
#include "sherd/verify/puzzle_check.h"
#include "sherd/verify/verify.h"

namespace sherd {
namespace {

using namespace stage;

// One piece's magnets as manifest.json reports them.
json magnets_json(const PieceMagnets& m) {
  json j = {{"planned", m.planned},
            {"placed", m.placed},
            {"base", m.base},
            {"engraved", m.engraved},
            {"problems", m.problems}};
  if (m.measured) {
    j["found"] = m.measured->found;
    json holes = json::array();
    for (const auto& h : m.measured->holes)
      holes.push_back({{"designed_mm3", h.designed_volume},
                       {"removed_mm3", h.removed_volume},
                       {"edge_distance_mm", h.edge_distance},
                       {"skin_mm", h.skin},
                       {"depth_mm", h.depth},
                       {"core_offset_mm", h.core_offset}});
    j["holes"] = holes;
    j["ok"] = m.measured->ok();
  }
  return j;
}

// A part's size lying its best way on the print bed: footprint and height.
json bed_json(const BedFit& f) { return json::array({f.width, f.depth, f.height}); }

json core_json(const CoreCheck& c) {
  json entry = {{"name", c.name}, {"stl", (fs::path("stl") / (c.name + ".stl")).string()}};
  if (!c.present) {
    entry["ok"] = false;
    entry["problems"] = c.problems;
    return entry;
  }
  const TopologyReport& r = c.topology;
  entry.update({{"ok", c.ok()},
                {"closed", r.closed()},
                {"oriented", r.consistently_oriented},
                {"volume_mm3", r.volume},
                {"triangles", r.triangles},
                {"components", r.components}});
  if (c.bed_fit) entry["on_bed_mm"] = bed_json(*c.bed_fit);
  if (!c.ok()) entry["problems"] = c.problems;
  return entry;
}

// The outline a piece's .scad gives now (its pN = [x, y, z]; points, in the
// order of its `outline = [...]` line), as unit vectors; empty when the file
// has no outline sherd can read.
std::vector<Vec3> scad_outline(const fs::path& scad) {
  std::ifstream in(scad);
  std::map<std::string, Vec3> points;
  std::vector<std::string> order;
  for (std::string line; std::getline(in, line);) {
    int k = 0;
    Vec3 v;
    char end = 0;
    if (std::sscanf(line.c_str(), " p%d = [ %lf , %lf , %lf ] %c", &k, &v.x, &v.y, &v.z, &end) ==
            5 &&
        end == ';') {
      points[fmt::format("p{}", k)] = v;
    } else if (const auto at = line.find("outline = [");
               at != std::string::npos && line.find_first_not_of(" ") == at) {
      const auto close = line.find(']', at);
      if (close == std::string::npos) return {};
      std::stringstream names(line.substr(at + 11, close - at - 11));
      for (std::string n; std::getline(names, n, ',');) {
        n.erase(0, n.find_first_not_of(" "));
        n.erase(n.find_last_not_of(" ") + 1);
        order.push_back(n);
      }
    }
  }
  std::vector<Vec3> outline;
  for (const auto& n : order) {
    const auto it = points.find(n);
    if (it == points.end() || norm(it->second) < 1e-9) return {};
    outline.push_back(normalized(it->second));
  }
  return outline.size() >= 3 ? outline : std::vector<Vec3>{};
}

// What the .scad files say now, for the README's "Editing a piece by hand":
// each piece is checked against the outline its .scad has (a point moved by
// hand in every piece that shares it moves their common boundary), and a point
// moved in some of the pieces that share it but not in the others (a gap or an
// overlap between neighbours) is a problem of each of them. Returns the plan
// with the edited outlines, and the problems by piece.
Plan with_edited_outlines(const Layout& out, const Plan& plan,
                          std::vector<std::vector<std::string>>& problems) {
  constexpr double kSame = 1e-6;  // the .scad's 9 digits are far closer
  Plan edited = plan;
  const std::size_t n = plan.pieces.size();
  problems.assign(n, {});
  std::vector<bool> same_count(n, false);
  for (std::size_t i = 0; i < n; ++i) {
    const PlannedPiece& p = plan.pieces[i];
    if (!p.holds_material || !fs::exists(out.scad(p.name))) continue;
    std::vector<Vec3> now = scad_outline(out.scad(p.name));
    if (now.empty()) continue;
    same_count[i] = now.size() == p.outline.size();
    bool moved = !same_count[i];
    for (std::size_t j = 0; !moved && j < now.size(); ++j)
      moved = norm(now[j] - p.outline[j]) > kSame;
    if (moved) edited.pieces[i].outline = std::move(now);
  }
  // Where piece i has the plan's point P now (nullopt: moved, to where is not known).
  auto where = [&](std::size_t i, std::size_t j) -> std::optional<Vec3> {
    const Vec3& at = plan.pieces[i].outline[j];
    if (same_count[i] || edited.pieces[i].outline.size() == plan.pieces[i].outline.size())
      return edited.pieces[i].outline[j];
    for (const Vec3& q : edited.pieces[i].outline)
      if (norm(q - at) <= kSame) return q;
    return std::nullopt;
  };
  // The pieces that share each point of the plan.
  struct Corner {
    std::size_t piece, index;
  };
  std::map<std::array<long long, 3>, std::vector<Corner>> shared;
  for (std::size_t i = 0; i < n; ++i) {
    if (!plan.pieces[i].holds_material) continue;
    for (std::size_t j = 0; j < plan.pieces[i].outline.size(); ++j) {
      const Vec3& v = plan.pieces[i].outline[j];
      shared[{std::llround(v.x * 1e7), std::llround(v.y * 1e7), std::llround(v.z * 1e7)}].push_back(
          {i, j});
    }
  }
  for (const auto& [key, corners] : shared) {
    if (corners.size() < 2) continue;
    std::vector<std::optional<Vec3>> at;
    for (const Corner& k : corners) at.push_back(where(k.piece, k.index));
    bool agree = true;
    for (std::size_t a = 1; a < at.size() && agree; ++a)
      agree = at[a].has_value() == at[0].has_value() && (!at[a] || norm(*at[a] - *at[0]) <= kSame);
    if (agree) continue;
    std::vector<std::string> moved, kept;
    for (std::size_t a = 0; a < corners.size(); ++a) {
      const PlannedPiece& p = plan.pieces[corners[a].piece];
      const bool was_moved = !at[a] || norm(*at[a] - p.outline[corners[a].index]) > kSame;
      (was_moved ? moved : kept).push_back(fmt::format("{} (p{})", p.name, corners[a].index));
    }
    const std::string line = fmt::format(
        "an outline point its neighbours share is not where they have it: moved by hand in {}{}; "
        "move it the same in every piece that shares it (scad/piece_NN.scad), then make",
        fmt::join(moved, ", "),
        kept.empty() ? std::string(" to different places")
                     : fmt::format(", not in {}", fmt::join(kept, ", ")));
    for (const Corner& k : corners)
      if (std::find(problems[k.piece].begin(), problems[k.piece].end(), line) ==
          problems[k.piece].end())
        problems[k.piece].push_back(line);
  }
  return edited;
}

}  // namespace

// The sheet staff assemble from: map, base pieces, magnets per piece, polarity.
void stage::write_assembly_sheet(const Config& c, const Layout& out, const Plan& plan) {
  AssemblySheet sheet;
  sheet.title = c.name();
  sheet.base_fused = c.at("base.fuse").get<bool>();
  // The pictures `sherd viewer` rendered, where they are.
  auto picture = [&](const std::string& name) {
    const fs::path rel = fs::path("pictures") / (name + ".png");
    return fs::exists(out.root / rel) ? rel.generic_string() : std::string();
  };
  sheet.exploded_picture = picture("exploded");
  for (const auto& p : plan.pieces) {
    sheet.thumbnails.push_back(p.holds_material ? picture(p.name) : "");
    AssemblyPiece a;
    a.base = p.base;
    a.printed = p.holds_material;
    for (const auto& m : p.magnets.magnets) a.magnets.push_back(m.direction);
    if (!p.magnets.problems.empty()) a.note = p.magnets.problems.front();
    sheet.pieces.push_back(a);
  }
  write_text_atomic(out.root / "assembly.html",
                    assembly_html(read_pattern_json(out.pattern_json()), sheet));
}

bool run_verify(const Config& c, const RunFlags& flags) {
  cancel::throw_if_cancelled("verify");
  Layout out(c.output());
  Plan plan = read_plan(out);
  PuzzleCheckOptions opt;
  opt.verify.sector_tolerance = c.at("verify.sector_tolerance").get<double>() + plan.kerf;
  opt.verify.volume_tolerance = c.at("verify.volume_tolerance").get<double>();
  opt.verify.check_volume_sum = plan.kerf == 0;
  opt.magnets = magnet_options(c);
  opt.magnets_enabled = c.at("magnets.enabled").get<bool>();
  opt.fused_base = c.at("base.fuse").get<bool>();
  opt.min_size_across = c.at("search.min_size_across").get<double>();
  opt.max_elongation = c.at("search.max_elongation").get<double>();
  opt.scad_of = [&](const std::string& name) { return out.scad(name); };
  opt.core_surface = out.mesh_dir() / "core_surface.stl";
  opt.star_shaped_core = c.at("core.star_shaped").get<bool>();
  opt.require_pull_off = pull_off_required(c);
  const PrintOptions print = print_options(c);
  opt.bed = print.bed;  // printed or not, a puzzle is made to be printed on it
  opt.bed_margin = print.margin;
  std::vector<std::vector<std::string>> outline_problems;
  const Plan as_edited = with_edited_outlines(out, plan, outline_problems);
  const PuzzleCheck check = check_puzzle(
      as_edited, read_pattern_json(out.pattern_json()), read_mesh(out.shell()),
      [&](const std::string& name) { return out.stl(name); }, core_targets(out), opt);
  const VerifyReport& report = check.report;

  json manifest = report_to_json(report);
  json render_log =
      fs::exists(out.render_log()) ? read_json(out.render_log(), "render") : json::object();
  // Size across and outer area measured on the STLs (the paper's 50.8 mm rule),
  // beside the search's estimate when the seed was chosen by `search`.
  json chosen = json::object();
  if (fs::exists(out.root / "search" / "candidates.json")) {
    json cands = read_json(out.root / "search" / "candidates.json", "search");
    if (cands.contains("chosen") && cands["chosen"].is_object() &&
        cands["chosen"].value("seed", std::uint64_t{0}) == plan.seed)
      chosen = cands["chosen"]["exact"];
  }
  for (std::size_t i = 0; i < manifest["pieces"].size(); ++i) {
    json& pm = manifest["pieces"][i];
    const PlannedPiece& planned = plan.pieces[i];
    const PieceVerdict& v = check.pieces[i];
    if (v.metrics) {
      const PieceMetrics& m = *v.metrics;
      pm["size_across_mm"] = m.size_across;
      pm["width_mm"] = m.width;
      pm["elongation"] = m.elongation;
      pm["outer_area_mm2"] = m.outer_area;
      if (chosen.contains("pieces")) {
        const json& e = chosen["pieces"][static_cast<std::size_t>(planned.index)];
        pm["search_estimate"] = {
            {"size_across_mm", e["size_across_mm"]},
            {"outer_area_mm2", e["outer_area_mm2"]},
            {"size_error", std::abs(e["size_across_mm"].get<double>() / m.size_across - 1)},
            {"area_error", std::abs(e["outer_area_mm2"].get<double>() / m.outer_area - 1)}};
      }
    }
    pm["magnets"] = magnets_json(v.magnets);
    pm["print"] = v.print;
    if (v.pull_off_share >= 0) pm["pull_off_share"] = v.pull_off_share;
    if (v.bed_fit) pm["on_bed_mm"] = bed_json(*v.bed_fit);
    for (const auto& w : v.warnings) {
      pm["warnings"].push_back(w);
      say(flags, fmt::format("verify: warning: {}: {}", pm["name"].get<std::string>(), w));
    }
    std::vector<std::string> problems = outline_problems[i];
    problems.insert(problems.end(), v.problems.begin(), v.problems.end());
    for (const auto& problem : problems) {
      pm["ok"] = false;
      manifest["ok"] = false;
      pm["problems"].push_back(problem);
    }
    pm["stl"] = (fs::path("stl") / (pm["name"].get<std::string>() + ".stl")).string();
    pm["scad"] = (fs::path("scad") / (pm["name"].get<std::string>() + ".scad")).string();
    // The bytes a reprint must give again (sherd reprint), once the STL itself is lost.
    if (const std::string sum = file_checksum(out.stl(planned.name)); !sum.empty())
      pm["stl_checksum"] = sum;
    for (const auto& j : render_log.value("jobs", json::array()))
      if (j["name"] == pm["name"])
        pm["render"] = {{"seconds", j["seconds"]}, {"engine", j["engine"]}};
  }
  json core = json::array();
  for (const CoreCheck& cc : check.core) {
    say(flags, fmt::format("verify: {} {}", cc.name, cc.ok() ? "ok" : cc.problems.at(0)));
    if (!cc.ok()) manifest["ok"] = false;
    core.push_back(core_json(cc));
    if (const std::string sum = file_checksum(out.stl(cc.name)); !sum.empty())
      core.back()["stl_checksum"] = sum;
  }
  manifest["core"] = core;
  manifest["core_magnet_holes"] = {{"count", check.core_holes},
                                   {"problems", check.core_hole_problems}};
  if (!check.core_hole_depths.empty())
    manifest["core_magnet_holes"]["depth_mm"] = check.core_hole_depths;
  for (const auto& problem : check.core_hole_problems) {
    say(flags, "verify: core hole: " + problem);
    manifest["ok"] = false;
  }
  // An STL in stl/ that is no part of this plan (one an earlier plan with more pieces left,
  // or a copy) would be printed with the rest: a problem, whatever it holds.
  {
    std::vector<std::string> known = core_targets(out);
    for (const auto& p : plan.pieces) known.push_back(p.name);
    json unlisted = json::array();
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(out.stl_dir(), ec)) {
      const fs::path& f = e.path();
      if (!e.is_regular_file() || f.extension() != ".stl" ||
          std::find(known.begin(), known.end(), f.stem().string()) != known.end())
        continue;
      unlisted.push_back((fs::path("stl") / f.filename()).string());
    }
    std::sort(unlisted.begin(), unlisted.end());
    for (const auto& f : unlisted) {
      say(flags, fmt::format("verify: {} is no part of this plan (left by an earlier one?): run "
                             "`sherd render`, which removes it, or delete it",
                             f.get<std::string>()));
      manifest["ok"] = false;
    }
    if (!unlisted.empty()) manifest["unlisted_stls"] = unlisted;
  }
  write_assembly_sheet(c, out, plan);
  manifest["puzzle"] = c.name();
  manifest["pattern"] = {
      {"kind", plan.pattern_kind}, {"seed", plan.seed}, {"pieces", plan.pieces.size()}};
  manifest["sectors"] = {{"r_near", plan.r_near}, {"r_far", plan.r_far}, {"kerf", plan.kerf}};
  manifest["config"] = "puzzle.json";
  // The engine of the last render and why it was the one, without paths (logs/render.json
  // has them, and each piece's).
  if (render_log.contains("engine"))
    manifest["render"] = {{"engine", render_log["engine"]},
                          {"engine_origin", render_log.value("engine_origin", "")},
                          {"fallback", render_log.contains("engine_fallback")}};
  write_json(out.manifest(), manifest);

  for (const auto& pm : manifest["pieces"])
    say(flags, fmt::format("verify: {} {:>10.0f} mm³ {:>7} triangles {} magnets  {}{}",
                           pm["name"].get<std::string>(), pm["volume_mm3"].get<double>(),
                           pm["triangles"].get<std::size_t>(), pm["magnets"].value("found", 0),
                           pm["ok"].get<bool>() ? "ok" : pm["problems"][0].get<std::string>(),
                           pm["print"].get<bool>() ? ""
                           : pm["present"].get<bool>()
                               ? " (fused to the core: print core.stl, not this one)"
                               : " (no material in its sector: nothing to print)"));
  for (const auto& problem : report.problems) say(flags, "verify: " + problem);
  bool ok = manifest["ok"].get<bool>();
  say(flags, fmt::format("verify: {} — pieces {:.6g} mm³, shell {:.6g} mm³ ({:.4f} % apart); {}",
                         ok ? "PASS" : "FAIL", report.pieces_volume, report.shell_volume,
                         100 * report.relative_volume_error, out.manifest().string()));
  return ok;
}

}  // namespace sherd
