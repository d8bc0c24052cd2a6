// `sherd reprint OUT PIECE`: one piece again, from the output folder alone.
#include <fstream>
#include <iterator>

#include "sherd/mesh/measure.h"
#include "sherd/mesh/read_mesh.h"
#include "sherd/pipeline/options.h"
#include "sherd/pipeline/solidify.h"
#include "sherd/pipeline/stage_util.h"
#include "sherd/print/print_plan.h"
#include "sherd/render/engine.h"

namespace sherd {
namespace {

using namespace stage;

std::string bytes_of(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// "3", "03" and "piece_03" all name piece_03.
std::string piece_name(const std::string& arg) {
  if (!arg.empty() && arg.find_first_not_of("0123456789") == std::string::npos)
    return fmt::format("piece_{:02d}", std::stoi(arg));
  return arg;
}

}  // namespace

bool run_reprint(const Config& c, const std::string& piece_arg, const RunFlags& flags) {
  Layout out(c.output());
  const std::string name = piece_name(piece_arg);
  json manifest = read_json(out.manifest(), "verify");
  const json* entry = nullptr;
  static const json kNone = json::array();
  std::string names;
  for (const char* list : {"pieces", "core"})
    for (const json& p : manifest.contains(list) ? manifest[list] : kNone) {
      names += (names.empty() ? "" : ", ") + p.at("name").get<std::string>();
      if (p.at("name") == name) entry = &p;
    }
  if (!entry)
    throw InputError(fmt::format("{}: no piece {} in this puzzle; its parts: {}",
                                 out.manifest().string(), name, names));

  // The engine that made the original, and the one at hand.
  const std::string recorded =
      entry->contains("render") ? (*entry)["render"].value("engine", "") : "";
  const std::string now =
      configured_engine(c, [&](const std::string& line) { say(flags, line); }).name();
  if (!recorded.empty() && recorded != now)
    say(flags,
        fmt::format("reprint: {} was rendered by {}; this machine has {}: the STL may differ "
                    "in its bytes, its volume is checked against the manifest",
                    name, recorded, now));

  // The original is moved aside; render makes the missing STL again (and only
  // it: the others are up to date), then the two are compared.
  const fs::path dir = out.root / "print" / ("reprint_" + name);
  fs::create_directories(dir);
  const fs::path stl = out.stl(name);
  const fs::path original = dir / "original.stl";
  const bool had_original = fs::exists(stl);
  if (had_original) fs::rename(stl, original);
  bool rendered = false;
  try {
    rendered = run_render(c, flags);
  } catch (...) {
    if (had_original) fs::rename(original, stl);
    throw;
  }
  if (!rendered || !fs::exists(stl)) {
    if (had_original) fs::rename(original, stl);
    throw EngineError(fmt::format("reprint: {} did not render; see logs/{}.log", name, name));
  }
  const fs::path fresh = dir / (name + ".stl");
  fs::copy_file(stl, fresh, fs::copy_options::overwrite_existing);
  PrintOptions opt = print_options(c);
  opt.only = {name};
  opt.folder = "print/reprint_" + name;
  const double volume = signed_volume(read_mesh(fresh));
  const double recorded_volume = entry->value("volume_mm3", 0.0);
  const double tolerance = c.at("verify.volume_tolerance").get<double>();
  if (had_original) {
    const bool same = bytes_of(fresh) == bytes_of(original);
    fs::rename(original, stl);  // the verified STL stays where it was
    if (same) {
      say(flags, fmt::format("reprint: {} is byte-identical to stl/{}.stl ({})", name, name,
                             file_checksum(fresh)));
    } else {
      say(flags, fmt::format("reprint: {} differs from stl/{}.stl in its bytes; volume {:.1f} mm³ "
                             "against {:.1f} in the manifest",
                             name, name, volume, recorded_volume));
      opt.stl_for[name] = fresh;
    }
  } else {
    // The STL was lost too: the checksum verify recorded in manifest.json, else
    // the one the last `sherd print` recorded.
    std::string recorded_sum = entry->value("stl_checksum", "");
    const char* recorded_in = "manifest.json";
    if (const fs::path pj = out.root / "print" / "print.json";
        recorded_sum.empty() && fs::exists(pj)) {
      recorded_in = "print/print.json";
      for (const json& p : read_json(pj, "print").value("parts", json::array()))
        if (p.value("name", "") == name) recorded_sum = p.value("stl_checksum", "");
    }
    const std::string sum = file_checksum(fresh);
    say(flags,
        recorded_sum.empty()
            ? fmt::format("reprint: stl/{}.stl was missing and is rendered again; no checksum "
                          "recorded to compare with, its volume is checked",
                          name)
        : recorded_sum == sum
            ? fmt::format("reprint: {} is byte-identical to the STL {} records ({})", name,
                          recorded_in, sum)
            : fmt::format("reprint: {} differs from the STL {} records ({} against {}); its "
                          "volume is checked",
                          name, recorded_in, sum, recorded_sum));
  }
  if (recorded_volume > 0 && std::abs(volume / recorded_volume - 1) > tolerance)
    throw GeometryError(
        fmt::format("reprint: {} came out with {:.1f} mm³, the manifest has {:.1f} mm³ "
                    "(more than verify.volume_tolerance = {} apart); see {}",
                    name, volume, recorded_volume, tolerance, fresh.string()));
  run_print(out.root, opt, [&](const std::string& line) { say(flags, line); });
  say(flags, fmt::format("reprint: {} ready to print: {}/plate_1.{}", name, opt.folder,
                         opt.slice ? "gcode" : "3mf (not sliced: print.slice is false)"));
  return true;
}

}  // namespace sherd
