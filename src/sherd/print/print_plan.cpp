#include "sherd/print/print_plan.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>

#include "sherd/base/errors.h"
#include "sherd/base/parallel.h"
#include "sherd/mesh/measure.h"
#include "sherd/mesh/read_mesh.h"
#include "sherd/print/orient.h"
#include "sherd/print/report.h"
#include "sherd/print/slicer.h"
#include "sherd/print/write_3mf.h"

namespace sherd {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;

// A printed part on its way to a plate.
struct Part {
  std::string name;
  std::string kind;  // "piece" or "core"
  std::string stl;   // relative to the output folder
  int magnets = 0;
  TriMesh placed;  // oriented, turned, corner at the origin
  Mat3 rotation;   // original frame -> bed frame (before the translation)
  Orientation orient;
  Footprint footprint;
  Placement where;
  int plate = 0;       // global, 0-based
  std::string misfit;  // why it fits no bed, or ""
};

struct Plate {
  std::string name;
  std::string group;  // "pieces" or "core"
  double layer_height = 0.2;
  std::vector<std::size_t> parts;
  SliceResult slice;
};

void write_text(const fs::path& path, const std::string& text) {
  const fs::path tmp = path.string() + ".tmp";
  {
    std::ofstream o(tmp, std::ios::binary);
    o << text;
    if (!o)
      throw OutputError(fmt::format("{}: cannot write (disk full or read-only?)", tmp.string()));
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) throw OutputError(fmt::format("{}: cannot write: {}", path.string(), ec.message()));
}

// Triangles of a piece's outer (painted) face: facing away from the sphere
// centre O, which is the origin of the puzzle's frame.
std::vector<bool> outer_faces(const TriMesh& m) {
  std::vector<bool> outer(m.triangles.size(), false);
  for (std::size_t i = 0; i < m.triangles.size(); ++i) {
    const auto& t = m.triangles[i];
    const Vec3 &a = m.vertices[t[0]], &b = m.vertices[t[1]], &c = m.vertices[t[2]];
    const Vec3 n = normalized(cross(b - a, c - a));
    const Vec3 centroid = (a + b + c) / 3.0;
    outer[i] = dot(n, normalized(centroid)) > 0.5;
  }
  return outer;
}

std::vector<Vec3> rotated(const std::vector<Vec3>& points, const Mat3& r) {
  std::vector<Vec3> out;
  out.reserve(points.size());
  for (const Vec3& p : points) out.push_back(r * p);
  return out;
}

std::string plate_parts_list(const Plate& plate, const std::vector<Part>& parts) {
  std::string s;
  for (std::size_t i : plate.parts) s += (s.empty() ? "" : ", ") + parts[i].name;
  return s;
}

std::string duration(double seconds) {
  const long m = std::lround(seconds / 60);
  return fmt::format("{} h {:02d} min", m / 60, m % 60);
}

// The printed parts of the output folder: pieces with "print" true, and the
// core's sections (or the whole core when it is not split).
std::vector<Part> printed_parts(const json& manifest, const std::vector<std::string>& only) {
  auto wanted = [&](const std::string& name) {
    return only.empty() || std::find(only.begin(), only.end(), name) != only.end();
  };
  std::vector<Part> parts;
  for (const json& p : manifest.value("pieces", json::array())) {
    if (!p.value("print", false) || !wanted(p.at("name").get<std::string>())) continue;
    Part part;
    part.name = p.at("name").get<std::string>();
    part.kind = "piece";
    part.stl = p.value("stl", "stl/" + part.name + ".stl");
    if (p.contains("magnets"))
      part.magnets = p["magnets"].value("found", p["magnets"].value("placed", 0));
    parts.push_back(std::move(part));
  }
  std::vector<const json*> core, sections;
  static const json none = json::array();
  for (const json& c : manifest.contains("core") ? manifest["core"] : none)
    (c.at("name").get<std::string>().find("section") != std::string::npos ? sections : core)
        .push_back(&c);
  for (const json* c : sections.empty() ? core : sections) {
    if (!wanted(c->at("name").get<std::string>())) continue;
    Part part;
    part.name = c->at("name").get<std::string>();
    part.kind = "core";
    part.stl = c->value("stl", "stl/" + part.name + ".stl");
    parts.push_back(std::move(part));
  }
  return parts;
}

json rotation_json(const Mat3& r) {
  json j = json::array();
  for (const auto& row : r.m) j.push_back({row[0], row[1], row[2]});
  return j;
}

}  // namespace

PrintSummary run_print(const fs::path& out, const PrintOptions& opt,
                       const std::function<void(const std::string&)>& say) {
  const fs::path manifest_path = out / "manifest.json";
  json manifest;
  {
    std::ifstream in(manifest_path);
    if (!in)
      throw InputError(
          fmt::format("{} is missing: run `sherd build` first", manifest_path.string()));
    try {
      manifest = json::parse(in);
    } catch (const json::parse_error& e) {
      throw InputError(fmt::format("{}: not valid JSON ({}); run `sherd verify` again",
                                   manifest_path.string(), e.what()));
    }
  }
  std::vector<Part> parts = printed_parts(manifest, opt.only);
  if (parts.empty() && !opt.only.empty())
    throw InputError(
        fmt::format("{}: no printed part is named {}", manifest_path.string(), opt.only.front()));
  if (parts.empty())
    throw InputError(fmt::format("{}: no piece has \"print\": true; run `sherd build` first",
                                 manifest_path.string()));

  // Orientation and footprint of each part, on threads of their own.
  OrientOptions oo;
  oo.overhang_deg = opt.overhang_deg;
  oo.outer_slack = opt.outer_slack;
  parallel_for(parts.size(), 0, [&](std::size_t i) {
    Part& p = parts[i];
    const fs::path stl = opt.stl_for.count(p.name) ? opt.stl_for.at(p.name) : out / p.stl;
    if (!fs::exists(stl))
      throw InputError(fmt::format("{} ({}) is missing: run `sherd render`", stl.string(), p.name));
    TriMesh mesh = read_mesh(stl);
    const bool piece = p.kind == "piece";
    std::vector<bool> outer = piece ? outer_faces(mesh) : std::vector<bool>{};
    const std::vector<Vec3> extra = piece ? radial_directions(mesh.vertices) : std::vector<Vec3>{};
    // On the hull's vertices: the same footprints and heights, for fewer points.
    const std::vector<Vec3> hull = hull_vertices(mesh.vertices);
    Misfit misfit = [&](const Mat3& r) { return bed_misfit(hull, r, opt.bed, opt.margin); };
    try {
      p.orient = choose_orientation(mesh, outer, extra, oo, misfit);
    } catch (const GeometryError& e) {
      Box b = bounding_box(mesh);
      p.misfit =
          (fmt::format("{} ({}, {:.0f} × {:.0f} × {:.0f} mm) does not fit the bed {:.0f} × {:.0f} "
                       "× {:.0f} mm with {:.0f} mm "
                       "margins (print.bed, print.margin): {}; use a larger bed, or more pieces or "
                       "core sections",
                       p.name, p.stl, b.size().x, b.size().y, b.size().z, opt.bed.x, opt.bed.y,
                       opt.bed.z, opt.margin, e.what()));
      return;
    }
    p.footprint = min_area_footprint(rotated(mesh.vertices, p.orient.rotation));
    p.rotation = rotation_z(p.footprint.angle) * p.orient.rotation;
    p.placed = place_on_bed(mesh, p.rotation);
  });

  // Plates: the pieces at the pieces' layer height, the core at its own.
  std::vector<Plate> plates;
  for (const std::string group : {"pieces", "core"}) {
    std::vector<std::size_t> members;
    std::vector<PackItem> items;
    for (std::size_t i = 0; i < parts.size(); ++i)
      if ((parts[i].kind == "piece") == (group == "pieces") && parts[i].misfit.empty()) {
        members.push_back(i);
        Box b = bounding_box(parts[i].placed);
        items.push_back({parts[i].name, b.size().x, b.size().y, b.size().z});
      }
    if (members.empty()) continue;
    std::vector<Placement> where = shelf_pack(items, opt.bed, opt.margin);
    const int first = static_cast<int>(plates.size());
    int count = 0;
    for (const Placement& w : where) count = std::max(count, w.plate + 1);
    for (int k = 0; k < count; ++k) {
      Plate pl;
      pl.group = group;
      pl.name = fmt::format("plate_{}", first + k + 1);
      pl.layer_height = group == "pieces" ? opt.layer_height : opt.core_layer_height;
      plates.push_back(pl);
    }
    for (std::size_t k = 0; k < members.size(); ++k) {
      Part& p = parts[members[k]];
      p.where = where[k];
      p.plate = first + where[k].plate;
      if (where[k].turned) {
        p.rotation = rotation_z(std::numbers::pi / 2) * p.rotation;
        p.placed = place_on_bed(p.placed, rotation_z(std::numbers::pi / 2));
      }
      plates[static_cast<std::size_t>(p.plate)].parts.push_back(members[k]);
    }
  }

  const fs::path dir = out / opt.folder;
  // Logs of a reprint's plates do not overwrite those of the whole puzzle.
  const std::string log_prefix =
      opt.folder == "print" ? "" : fs::path(opt.folder).filename().string() + "_";
  fs::create_directories(dir);
  for (const auto& e : fs::directory_iterator(dir))  // plates of an earlier run
    if (e.path().filename().string().rfind("plate_", 0) == 0) fs::remove(e.path());
  const fs::path profile = dir / "profile.ini";
  if (opt.profile.empty()) {
    write_text(profile, bundled_profile());
  } else {
    std::ifstream in(opt.profile);
    if (!in)
      throw InputError(fmt::format("print.profile = \"{}\": cannot open the profile", opt.profile));
    std::stringstream s;
    s << in.rdbuf();
    write_text(profile, s.str());
  }
  for (Plate& pl : plates) {
    std::vector<PlateObject> objects;
    for (std::size_t i : pl.parts)
      objects.push_back({parts[i].name, &parts[i].placed, {parts[i].where.x, parts[i].where.y, 0}});
    write_3mf(dir / (pl.name + ".3mf"), objects,
              fmt::format("{} {}", manifest.value("puzzle", ""), pl.name));
  }
  say(fmt::format("print: {} parts on {} plates of {:.0f} × {:.0f} mm ({}/plate_N.3mf)",
                  parts.size(), plates.size(), opt.bed.x, opt.bed.y, opt.folder));

  // A part that fits no bed is an error, but the others are planned all the same.
  std::vector<std::string> misfits;
  for (const Part& p : parts)
    if (!p.misfit.empty()) {
      misfits.push_back(p.misfit);
      say("print: " + p.misfit);
    }

  // Slice every plate, one at a time (the slicer uses every core itself).
  std::string slicer_name, version;
  std::vector<std::string> errors;
  if (opt.slice) {
    fs::path slicer = find_slicer(opt.slicer);
    slicer_name = slicer.filename().string();
    version = slicer_version(slicer);
    for (Plate& pl : plates) {
      SliceJob job;
      job.input = dir / (pl.name + ".3mf");
      job.gcode = dir / (pl.name + ".gcode");
      job.profile = profile;
      job.timeout = opt.slice_timeout;
      job.overrides = {"--layer-height",
                       fmt::format("{}", pl.layer_height),
                       "--fill-density",
                       fmt::format("{}%", 100 * opt.infill),
                       "--support-material-threshold",
                       fmt::format("{}", std::lround(90 - opt.overhang_deg)),
                       "--bed-shape",
                       fmt::format("0x0,{0}x0,{0}x{1},0x{1}", opt.bed.x, opt.bed.y),
                       "--max-print-height",
                       fmt::format("{}", opt.bed.z)};
      pl.slice = slice(slicer, job);
      fs::create_directories(out / "logs");
      write_text(out / "logs" / ("slice_" + log_prefix + pl.name + ".log"), pl.slice.log);
      if (!pl.slice.ok) {
        errors.push_back(
            fmt::format("{} ({}): {}", pl.name, plate_parts_list(pl, parts), pl.slice.error));
        say("print: " + errors.back());
        continue;
      }
      const GcodeEstimate& e = pl.slice.estimate;
      say(
          fmt::format("print: {} {} parts, {:.0f} mm high in {} mm layers: {}, {:.1f} m, {:.0f} "
                      "g{} (sliced in {:.0f} s)",
                      pl.name, pl.parts.size(), e.height, pl.layer_height, duration(e.seconds),
                      e.filament_mm / 1000, e.filament_g, e.supports ? ", supports" : "",
                      pl.slice.wall_seconds));
    }
  }

  // print.json: plates, parts, totals, bill of materials and cost.
  json j;
  j["puzzle"] = manifest.value("puzzle", "");
  j["slicer"] = {{"program", slicer_name}, {"version", version}, {"sliced", opt.slice}};
  j["profile"] = opt.folder + "/profile.ini";
  j["settings"] = {{"bed_mm", {opt.bed.x, opt.bed.y, opt.bed.z}},
                   {"margin_mm", opt.margin},
                   {"overhang_deg", opt.overhang_deg},
                   {"layer_height_mm", opt.layer_height},
                   {"core_layer_height_mm", opt.core_layer_height},
                   {"infill", opt.infill},
                   {"material", "PLA"}};
  PrintSummary sum;
  sum.plates = static_cast<int>(plates.size());
  sum.parts = static_cast<int>(parts.size());
  sum.sliced = opt.slice && errors.empty() && misfits.empty();
  double metres = 0, cm3 = 0;
  j["plates"] = json::array();
  for (const Plate& pl : plates) {
    json pj = {{"name", pl.name},
               {"group", pl.group},
               {"layer_height_mm", pl.layer_height},
               {"3mf", opt.folder + "/" + pl.name + ".3mf"},
               {"parts", json::array()}};
    for (std::size_t i : pl.parts) pj["parts"].push_back(parts[i].name);
    if (opt.slice && pl.slice.ok) {
      const GcodeEstimate& e = pl.slice.estimate;
      pj.update({{"gcode", opt.folder + "/" + pl.name + ".gcode"},
                 {"seconds", e.seconds},
                 {"time", duration(e.seconds)},
                 {"filament_m", e.filament_mm / 1000},
                 {"filament_cm3", e.filament_cm3},
                 {"filament_g", e.filament_g},
                 {"height_mm", e.height},
                 {"supports", e.supports},
                 {"parts_with_supports", std::vector<std::string>(e.objects_with_supports.begin(),
                                                                  e.objects_with_supports.end())},
                 {"slice_seconds", pl.slice.wall_seconds}});
      sum.seconds += e.seconds;
      sum.filament_g += e.filament_g;
      metres += e.filament_mm / 1000;
      cm3 += e.filament_cm3;
    } else if (opt.slice) {
      pj["error"] = pl.slice.error;
    }
    j["plates"].push_back(pj);
  }
  j["parts"] = json::array();
  for (const Part& p : parts) {
    if (!p.misfit.empty()) {
      j["parts"].push_back(
          {{"name", p.name}, {"kind", p.kind}, {"stl", p.stl}, {"error", p.misfit}});
      continue;
    }
    const Plate& pl = plates[static_cast<std::size_t>(p.plate)];
    Box b = bounding_box(p.placed);
    json pj = {{"name", p.name},
               {"kind", p.kind},
               {"stl", p.stl},
               {"plate", pl.name},
               {"position_mm", {p.where.x, p.where.y}},
               {"size_mm", {b.size().x, b.size().y, b.size().z}},
               {"rotation", rotation_json(p.rotation)},
               {"down", {p.orient.down.x, p.orient.down.y, p.orient.down.z}},
               {"orientations_tried", p.orient.candidates},
               {"overhang_mm2", p.orient.overhang.area},
               {"outer_on_supports_mm2", p.orient.overhang.outer_area},
               {"overhang_as_modelled_mm2", p.orient.as_modelled.area},
               {"bed_contact_mm2", p.orient.overhang.contact},
               {"magnets", p.magnets},
               {"stl_checksum",
                file_checksum(opt.stl_for.count(p.name) ? opt.stl_for.at(p.name) : out / p.stl)}};
    if (opt.slice && pl.slice.ok)
      pj["supports"] = pl.slice.estimate.objects_with_supports.count(p.name) > 0;
    j["parts"].push_back(pj);
  }
  // Magnets: one in every piece hole and one in every core hole.
  int piece_magnets = 0;
  for (const Part& p : parts) piece_magnets += p.magnets;
  const bool core_printed =
      std::any_of(parts.begin(), parts.end(), [](const Part& p) { return p.kind == "core"; });
  const int core_magnets =
      core_printed ? manifest.value("core_magnet_holes", json::object()).value("count", 0) : 0;
  sum.magnets = piece_magnets + core_magnets;
  const double hole_d = opt.magnet_diameter + opt.hole_diameter_clearance;
  const double plaster_cm3 = sum.magnets * std::numbers::pi / 4 * hole_d * hole_d *
                             (opt.hole_depth_clearance + opt.plaster_cover) / 1000;
  const double plaster_g = plaster_cm3 * opt.plaster_density;
  j["totals"] = {{"plates", sum.plates},          {"parts", sum.parts},
                 {"seconds", sum.seconds},        {"hours", sum.seconds / 3600},
                 {"time", duration(sum.seconds)}, {"filament_m", metres},
                 {"filament_cm3", cm3},           {"filament_g", sum.filament_g},
                 {"complete", sum.sliced}};
  j["bill"] = {
      {"filament", {{"material", "PLA, 1.75 mm"}, {"kg", sum.filament_g / 1000}, {"m", metres}}},
      {"magnets",
       {{"count", sum.magnets},
        {"in_pieces", piece_magnets},
        {"in_core", core_magnets},
        {"size",
         fmt::format("Ø{} × {} mm disc, N52 (paper)", opt.magnet_diameter, opt.magnet_height)},
        {"polarity",
         "every piece magnet with the same pole facing out of its hole (towards the core), "
         "every core magnet with the other pole facing out: any piece then holds anywhere "
         "on the core, and loose pieces push each other away"}}},
      {"plaster",
       {{"holes", sum.magnets},
        {"cm3", plaster_cm3},
        {"g", plaster_g},
        {"how",
         fmt::format("fills the {} mm above each magnet and {} mm over the hole, sanded flush "
                     "(paper section 4.5)",
                     opt.hole_depth_clearance, opt.plaster_cover)}}}};
  const Prices& pr = opt.prices;
  json cost = {{"currency", pr.currency},
               {"filament", sum.filament_g / 1000 * pr.filament_per_kg},
               {"magnets", sum.magnets * pr.magnet},
               {"plaster", plaster_g / 1000 * pr.plaster_per_kg},
               {"machine", sum.seconds / 3600 * pr.machine_per_hour},
               {"prices",
                {{"filament_per_kg", pr.filament_per_kg},
                 {"magnet", pr.magnet},
                 {"plaster_per_kg", pr.plaster_per_kg},
                 {"machine_per_hour", pr.machine_per_hour}}}};
  cost["total"] = cost["filament"].get<double>() + cost["magnets"].get<double>() +
                  cost["plaster"].get<double>() + cost["machine"].get<double>();
  j["cost"] = cost;
  j["errors"] = misfits;
  for (const std::string& e : errors) j["errors"].push_back(e);
  j["ok"] = j["errors"].empty();
  write_text(dir / "print.json", j.dump(2) + "\n");
  write_text(dir / "print.html", print_html(j));
  if (!misfits.empty())
    throw GeometryError(misfits.size() == 1
                            ? misfits.front()
                            : fmt::format("{} (and {} more parts; see {}/print.json)",
                                          misfits.front(), misfits.size() - 1, opt.folder));
  if (!errors.empty())
    throw EngineError(fmt::format(
        "{}{}; see logs/slice_{}{}.log", errors.front(),
        errors.size() > 1 ? fmt::format(" (and {} more plates)", errors.size() - 1) : "",
        log_prefix, errors.front().substr(0, errors.front().find(' '))));
  if (opt.slice)
    say(fmt::format("print: {} plates, {}, {:.0f} g of PLA, {} magnets, {:.2f} {} ({}/print.html)",
                    sum.plates, duration(sum.seconds), sum.filament_g, sum.magnets,
                    cost["total"].get<double>(), pr.currency, opt.folder));
  return sum;
}

}  // namespace sherd
