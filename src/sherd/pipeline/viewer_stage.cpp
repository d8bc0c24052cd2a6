// `sherd viewer`: puzzle.glb and viewer.html from the verified STLs.
#include <cmath>

#include "sherd/mesh/read_mesh.h"
#include "sherd/pipeline/stage_util.h"
#include "sherd/render/process.h"
#include "sherd/report/assembly_svg.h"
#include "sherd/report/pattern_svg.h"
#include "sherd/viewer/viewer_html.h"
#include "sherd/viewer/write_glb.h"

namespace sherd {
namespace {

using namespace stage;

// A core section's STL lies on its first cut face, as printed (scad-templates/shell.scad,
// sherd_core_section: rotate([90, 0, 0]) rotate([0, 0, -a0]) of wedge k of K): turned back
// to its place in the core, in the puzzle frame.
void place_section(TriMesh& mesh, int k, int sections) {
  const double a0 = 2 * std::acos(-1.0) * k / sections, c = std::cos(a0), s = std::sin(a0);
  for (Vec3& v : mesh.vertices) {
    const Vec3 u{v.x, v.z, -v.y};                     // undo rotate([90, 0, 0])
    v = {c * u.x - s * u.y, s * u.x + c * u.y, u.z};  // undo rotate([0, 0, -a0])
  }
}

// Every printed part the manifest names: the pieces to print, then the core's
// sections (or the whole core when it is not split), as `sherd print` plans them.
ViewerScene scene_of(const Config& c, const Layout& out) {
  const json manifest = read_json(out.manifest(), "verify");
  const Plan plan = read_plan(out);
  ViewerScene scene;
  scene.title = c.name();
  scene.polarity = polarity_rule();
  scene.base_fused = c.at("base.fuse").get<bool>();
  auto mesh_of = [&](const std::string& stl) {
    const fs::path path = out.root / stl;
    if (!fs::exists(path))
      throw InputError(
          fmt::format("{} is missing: run `sherd render` and `sherd verify` first", path.string()));
    return read_mesh(path);
  };
  for (const json& pm : manifest.at("pieces")) {
    if (!pm.value("print", false)) continue;
    const std::string name = pm.at("name").get<std::string>();
    ViewerPart part;
    part.name = name;
    part.kind = "piece";
    part.number = name.substr(name.find('_') + 1);
    part.stl = pm.value("stl", (fs::path("stl") / (name + ".stl")).string());
    for (const PlannedPiece& p : plan.pieces)
      if (p.name == name) {
        part.index = p.index;
        part.base = p.base;
        for (const Magnet& m : p.magnets.magnets)
          part.magnets.push_back({m.direction * m.piece_face_r, m.direction});
      }
    part.colour = soft_colour(part.index);
    part.mesh = mesh_of(part.stl);
    part.full_triangles = part.mesh.triangles.size();
    scene.parts.push_back(std::move(part));
  }
  std::vector<const json*> core, sections;
  const json core_list = manifest.value("core", json::array());
  for (const json& cj : core_list)
    (cj.at("name").get<std::string>().find("section") != std::string::npos ? sections : core)
        .push_back(&cj);
  for (const json* cj : sections.empty() ? core : sections) {
    ViewerPart part;
    part.name = cj->at("name").get<std::string>();
    part.kind = sections.empty() ? "core" : "core_section";
    part.stl = cj->value("stl", (fs::path("stl") / (part.name + ".stl")).string());
    part.colour = "#cfc9bf";
    part.mesh = mesh_of(part.stl);
    part.full_triangles = part.mesh.triangles.size();
    if (!sections.empty()) {
      const std::string digits = part.name.substr(part.name.find_last_not_of("0123456789") + 1);
      if (digits.empty())
        throw InputError(fmt::format("{}: core part {} has no section number",
                                     out.manifest().string(), part.name));
      // Section n is wedge (n - 1) mod K of its tier (core_section_scad); the tiers keep their z.
      const int wedges = c.at("core.sections").get<int>();
      place_section(part.mesh, (std::stoi(digits) - 1) % std::max(1, wedges), wedges);
    }
    scene.parts.push_back(std::move(part));
  }
  return scene;
}

// pictures/ for the assembly sheet, from viewer.html in headless chromium
// (scripts/viewer-pictures.mjs); the sheet is written again with them. Without chromium
// the sheet keeps its map and table, and the line says why.
void render_pictures(const Config& c, const Layout& out, const fs::path& root,
                     const RunFlags& flags) {
  std::error_code ec;
  fs::remove_all(out.root / "pictures", ec);  // none of an earlier puzzle
  const fs::path script = root / "scripts" / "viewer-pictures.mjs";
  const auto node = find_on_path("node");
  if (!node || !fs::exists(script)) {
    say(flags,
        "viewer: no pictures for assembly.html: node or scripts/viewer-pictures.mjs is "
        "missing (run scripts/bootstrap.sh)");
    return;
  }
  const auto t0 = std::chrono::steady_clock::now();
  const CaptureResult r = run_capture({node->string(), script.string(), out.root.string()}, 300);
  if (r.exit_code != 0) {
    std::string why = r.timed_out ? "timed out after 300 s" : r.output;
    while (!why.empty() && (why.back() == '\n' || why.back() == ' ')) why.pop_back();
    if (const auto nl = why.rfind('\n'); nl != std::string::npos) why = why.substr(nl + 1);
    say(flags, fmt::format("viewer: no pictures for assembly.html: {}", why));
    fs::remove_all(out.root / "pictures", ec);
  } else {
    say(flags, fmt::format("viewer: pictures/ (exploded view, every piece) in {:.1f} s",
                           seconds_since(t0)));
  }
  write_assembly_sheet(c, out, read_plan(out));
}

std::string megabytes(std::size_t bytes) {
  return fmt::format("{:.1f} MB", static_cast<double>(bytes) / 1e6);
}

}  // namespace

bool run_viewer_stage(const Config& c, const RunFlags& flags) {
  const Layout out(c.output());
  ViewerScene scene = scene_of(c, out);
  std::size_t full = 0;
  for (const ViewerPart& p : scene.parts) full += p.full_triangles;
  const std::size_t shown =
      simplify_for_display(scene, c.at("viewer.max_triangles").get<std::size_t>());
  const std::string glb = glb_bytes(scene);
  write_text_atomic(out.root / "puzzle.glb", glb);
  std::string line = fmt::format("viewer: puzzle.glb, {} parts, {} of {} triangles, {}",
                                 scene.parts.size(), shown, full, megabytes(glb.size()));
  const fs::path root = find_three_root();
  const std::optional<ThreeSources> three = root.empty() ? std::nullopt : read_three(root);
  if (!three) {
    std::error_code ec;  // no page or pictures of an earlier puzzle beside this one's GLB
    fs::remove(out.root / "viewer.html", ec);
    if (fs::remove_all(out.root / "pictures", ec) > 0) write_assembly_sheet(c, out, read_plan(out));
    say(flags, line +
                   "; viewer.html not written: node_modules/three is missing (run "
                   "scripts/bootstrap.sh, or set SHERD_ROOT to the folder that holds it)");
    return true;
  }
  const std::string html = viewer_html(scene, glb, *three);
  write_text_atomic(out.root / "viewer.html", html);
  say(flags,
      fmt::format("{}; viewer.html, {} (three {})", line, megabytes(html.size()), three->version));
  if (c.at("viewer.pictures").get<bool>()) {
    render_pictures(c, out, root, flags);
  } else if (std::error_code ec; fs::remove_all(out.root / "pictures", ec) > 0) {
    write_assembly_sheet(c, out, read_plan(out));  // none of an earlier run's pictures
  }
  return true;
}

}  // namespace sherd
