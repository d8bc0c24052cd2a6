#include "sherd/scad/emit.h"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "sherd/base/cancel.h"
#include "sherd/base/errors.h"
#include "sherd/puzzle/cap_triangulation.h"
#include "sherd/scad/escape.h"
#include "sherd/scad/literals.h"

namespace sherd {
namespace {

std::string vec(const Vec3& v, int digits) {
  return fmt::format("[{}, {}, {}]", scad_number(v.x, digits), scad_number(v.y, digits),
                     scad_number(v.z, digits));
}

//! Every line of text as a `// ` comment line.
std::string comment_lines(const std::string& text) {
  std::string out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);)
    out += line.empty() ? "//\n" : "// " + line + "\n";
  return out;
}

//! Nine digits read well, but a sliver cap triangle of a ragged outline may
//! flip when its points are rounded; then the piece keeps every digit.
int digits_for(const SectorGeometry& g) {
  std::vector<Vec3> rounded;
  for (const Vec3& d : g.cap_directions) {
    Vec3 r;
    for (int k = 0; k < 3; ++k) r[k] = std::stod(scad_number(d[k]));
    rounded.push_back(r);
  }
  for (const auto& t : g.cap_triangles)
    if (orient(rounded[t[0]], rounded[t[1]], rounded[t[2]]) <= 0) return 17;
  return 9;
}

// [dirs, cap, n_outline] of a sector geometry, on one line per list.
std::string sector_lists(const SectorGeometry& g) {
  const int digits = digits_for(g);
  std::string s = "[";
  for (std::size_t i = 0; i < g.cap_directions.size(); ++i)
    s += (i ? ", " : "") + vec(g.cap_directions[i], digits);
  s += "], [";
  for (std::size_t i = 0; i < g.cap_triangles.size(); ++i) {
    const auto& t = g.cap_triangles[i];
    s += fmt::format("{}[{}, {}, {}]", i ? ", " : "", t[0], t[1], t[2]);
  }
  return s + fmt::format("], {}", g.outline_size);
}

}  // namespace

std::string piece_scad(const PieceScad& p) {
  const SectorGeometry& g = p.sector;
  const int n = g.outline_size;
  if (n < 3 || static_cast<int>(g.cap_directions.size()) < n || g.cap_triangles.empty())
    throw GeometryError(
        fmt::format("{}: sector has no cap triangulation; run sector_geometry() first", p.name));
  const int digits = digits_for(g);
  std::string s;
  s += fmt::format("// {}: fragment {} of {} of a {} pattern, seed {}.\n", p.name, p.index + 1,
                   p.count, p.pattern_kind, p.seed);
  s += fmt::format("// Made with r_near = {}, r_far = {}, kerf = {}, shell {}.\n",
                   scad_number(g.r_near), scad_number(g.r_far), scad_number(p.kerf),
                   scad_string_literal(p.shell_path));
  s += comment_lines(p.comment);
  s += "// Edit the points and re-render with `make stl/" + p.name +
       ".stl` in the output folder.\n\n";
  s += "use <puzzle.scad>\ninclude <params.scad>\n\n";
  s +=
      "// Fragment outline: unit vectors from the centre O, counter-clockwise seen from outside.\n";
  for (int i = 0; i < n; ++i) s += fmt::format("p{} = {};\n", i, vec(g.cap_directions[i], digits));
  s += "outline = [";
  for (int i = 0; i < n; ++i) s += fmt::format("{}p{}", i ? ", " : "", i);
  s += "];\n\n";
  s += "// Steiner points inside the outline, so the flat caps stay close to spheres.\n";
  s += "steiner = [";
  for (std::size_t i = n; i < g.cap_directions.size(); ++i)
    s += fmt::format("{}\n  {}", i > static_cast<std::size_t>(n) ? "," : "",
                     vec(g.cap_directions[i], digits));
  s += g.cap_directions.size() > static_cast<std::size_t>(n) ? "\n];\n" : "];\n";
  s += "// Cap triangles over concat(outline, steiner), counter-clockwise seen from outside.\n";
  s += "cap = [";
  for (std::size_t i = 0; i < g.cap_triangles.size(); ++i) {
    const auto& t = g.cap_triangles[i];
    s += fmt::format("{}[{}, {}, {}]", i == 0 ? "" : (i % 8 == 0 ? ",\n  " : ", "), t[0], t[1],
                     t[2]);
  }
  s += "];\n\n";
  std::string extra;
  if (!p.holes.empty()) {
    s += "// Magnet holes: [axis, r0, r1, radius, origin]: along the line origin + t axis (the\n"
         "// inner face's normal) from t = r0 (inside the inner face) to the bottom at r1, 4.3 mm\n"
         "// below the face; magnet_hole_r is in params.scad.\n";
    s += "holes = " +
         holes_scad(p.holes, p.magnet_hole_radius ? kMagnetHoleRadius : "",
                    p.magnet_hole_radius.value_or(0)) +
         ";\n";
    extra += ", holes = holes";
  }
  if (!p.paper_holes.empty()) {
    s += "// Magnet holes by the paper's construction: [axis, radius, offset, length].\n";
    s += "paper_holes = " + paper_holes_scad(p.paper_holes) + ";\n";
    extra += ", paper_holes = paper_holes";
  }
  if (!p.engraving.empty()) {
    s += "// The piece number, cut into the inner face.\n";
    s += "engraving = " + solids_scad(p.engraving) + ";\n";
    extra += ", engraving = engraving";
  }
  if (!p.taken.empty()) {
    s += "// Loose parts of neighbouring sectors that touch this piece (pattern.adopt): the shell\n"
         "// in the donor's sector [dirs, cap, n_outline] (as in its .scad) inside its box\n"
         "// [dirs, cap, n_outline, r0, r1] (its `given`). Such a piece imports the whole shell.\n";
    s += "taken = [";
    bool first = true;
    for (std::size_t i = 0; i < p.taken.size(); ++i) {
      const TakenPart& t = p.taken[i];
      if (!t.region.empty()) continue;
      s += fmt::format("{}\n  // {:.1f} cm³ from {}", first ? "" : ",", t.volume / 1000, t.from);
      first = false;
      for (std::size_t b = 0; b < t.boxes.size(); ++b)
        s += fmt::format("{}\n  [{}, {}, {}, {}]", b ? "," : "", sector_lists(t.donor),
                         sector_lists(t.boxes[b]), scad_number(t.boxes[b].r_near),
                         scad_number(t.boxes[b].r_far));
    }
    s += "\n];\n";
    extra += ", taken = taken";
    if (std::any_of(p.taken.begin(), p.taken.end(),
                    [](const TakenPart& t) { return !t.region.empty(); })) {
      s += "// Loose parts that lie too close to the rest of their piece for a box: the shell in\n"
           "// the donor's sector [dirs, cap, n_outline] inside the part's own surface, grown\n"
           "// 0.01 mm, or a third of its gap to the rest when less (a file the donor imports "
           "too).\n";
      s += "taken_regions = [";
      first = true;
      for (const TakenPart& t : p.taken) {
        if (t.region.empty()) continue;
        s += fmt::format("{}\n  // {:.1f} cm³ from {}\n  [{}, {}]", first ? "" : ",",
                         t.volume / 1000, t.from, sector_lists(t.donor),
                         scad_string_literal(t.region));
        first = false;
      }
      s += "\n];\n";
      extra += ", taken_regions = taken_regions";
    }
  }
  if (!extra.empty()) {
    s += "\n";
    if (p.hole_sides != 32) extra += fmt::format(", hole_sides = {}", p.hole_sides);
  }
  std::string solid = "shell_file";
  if (!p.chunk_path.empty() && p.taken.empty()) {
    s += fmt::format(
        "// The shell within {} mm of this sector's walls, cut by sherd so the import is small;\n"
        "// to move the outline further than that, write shell_file instead of chunk_file.\n",
        scad_number(p.chunk_margin));
    s += "chunk_file = " + scad_string_literal(p.chunk_path) + ";\n";
    solid = "chunk_file";
  }
  const std::string call = "sherd_piece(" + solid +
                           ", concat(outline, steiner), cap, len(outline), r_near, r_far, kerf" +
                           extra + ");\n";
  if (p.given.empty()) return s + call;
  s += "\n// Loose parts of this sector's shell that touch no other part of this piece go to the\n"
       "// neighbour they touch (pattern.adopt). Each is the material inside a box, a sector\n"
       "// [dirs, cap, n_outline, r0, r1] like this one's: cut off here, added there.\n";
  s += "given = [";
  bool first = true;
  std::string regions;
  for (const GivenPart& part : p.given) {
    if (!part.region.empty()) {
      regions += fmt::format("  import({}); // {:.1f} cm³ to {}\n",
                             scad_string_literal(part.region), part.volume / 1000, part.to);
      continue;
    }
    s += fmt::format("{}\n  // {:.1f} cm³ to {}", first ? "" : ",", part.volume / 1000, part.to);
    first = false;
    for (std::size_t b = 0; b < part.boxes.size(); ++b)
      s += fmt::format("{}\n  [{}, {}, {}]", b ? "," : "", sector_lists(part.boxes[b]),
                       scad_number(part.boxes[b].r_near), scad_number(part.boxes[b].r_far));
  }
  s += "\n];\n\n";
  if (!regions.empty())
    s += "// Loose parts too close to the rest of this piece for a box: each part's own surface,\n"
         "// grown 0.01 mm, or a third of its gap to the rest when less.\n";
  return s + "difference() {\n  " + call +
         "  for (b = given) sherd_sector(b[0], b[1], b[2], b[3], b[4]);\n" + regions + "}\n";
}

std::string params_scad(const ParamsScad& p) {
  if (!(p.r_near > 0 && p.r_far > p.r_near))
    throw ConfigError(fmt::format(
        "params.scad: need 0 < r_near < r_far, got r_near = {}, r_far = {}", p.r_near, p.r_far));
  if (!(p.kerf >= 0))
    throw ConfigError(fmt::format("params.scad: kerf = {} must be 0 or more", p.kerf));
  std::string s =
      "// params.scad: parameters shared by every piece; edit here to change them all.\n";
  s += comment_lines(p.comment);
  s += "\n// The shell (the artefact's 10 mm skin), relative to this folder.\n";
  s += fmt::format("shell_file = {};\n", scad_string_literal(p.shell_path));
  s += "// Sectors run from r_near (inside the core) to r_far (beyond the artefact), mm from O.\n";
  s += fmt::format("r_near = {};\nr_far = {};\n", scad_number(p.r_near), scad_number(p.r_far));
  s += "// Gap between neighbouring pieces, mm (0: pieces fit exactly).\n";
  s += fmt::format("kerf = {};\n", scad_number(p.kerf));
  if (p.magnet_hole_radius) {
    s += "// Magnet hole radius, mm: (magnets.diameter + magnets.diameter_clearance) / 2; each\n"
         "// hole is a prism around that circle (so the magnet always fits). The holes name it.\n";
    s += fmt::format("{} = {};\n", kMagnetHoleRadius,
                     scad_number(*p.magnet_hole_radius, kHoleDigits));
  }
  for (const auto& [name, value] : p.extra) {
    const bool ok = !name.empty() && !std::isdigit(static_cast<unsigned char>(name[0])) &&
                    std::all_of(name.begin(), name.end(), [](char c) {
                      return std::isalnum(static_cast<unsigned char>(c)) || c == '_';
                    });
    if (!ok)
      throw ConfigError(fmt::format("params.scad: \"{}\" is not an OpenSCAD variable name", name));
    s += fmt::format("{} = {};\n", name, scad_number(value));
  }
  return s;
}

void write_text_atomic(const std::filesystem::path& path, const std::string& text) {
  const std::filesystem::path tmp =
      path.string() + fmt::format(".tmp{}", static_cast<long>(::getpid()));
  {
    std::ofstream out;
    {
      std::lock_guard created(cancel::file_mutex());  // none after a stopped run's cleanup
      out.open(tmp, std::ios::binary | std::ios::trunc);
    }
    if (!out)
      throw OutputError(fmt::format("cannot write {}: check that its folder exists and is writable",
                                    tmp.string()));
    out << text;
    out.close();
    if (!out) {
      std::remove(tmp.c_str());
      throw OutputError(fmt::format("writing {} failed (disk full?)", tmp.string()));
    }
  }
  std::error_code ec;
  {
    std::lock_guard renamed(cancel::file_mutex());
    std::filesystem::rename(tmp, path, ec);
  }
  if (ec) {
    std::remove(tmp.c_str());
    throw OutputError(
        fmt::format("cannot rename {} to {}: {}", tmp.string(), path.string(), ec.message()));
  }
}

}  // namespace sherd
