#include "sherd/batch/collection.h"

#include <fmt/format.h>

#include <algorithm>
#include <fstream>
#include <map>

#include "sherd/base/checksum.h"
#include "sherd/base/errors.h"
#include "sherd/pipeline/config.h"
#include "sherd/scad/emit.h"

namespace sherd {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;

std::string lower(std::string s) {
  for (char& ch : s) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  return s;
}

bool is_scan_file(const fs::directory_entry& e) {
  if (!e.is_regular_file()) return false;
  const std::string name = e.path().filename().string();
  if (name.empty() || name[0] == '.') return false;
  const auto& exts = scan_extensions();
  return std::find(exts.begin(), exts.end(), lower(e.path().extension().string())) != exts.end();
}

// A name that makes a folder and a file name and needs no quoting in a log line.
bool good_name(const std::string& s) {
  return !s.empty() && s[0] != '.' && s[0] != '-' && std::all_of(s.begin(), s.end(), [](char ch) {
    return std::isalnum(static_cast<unsigned char>(ch)) || ch == '-' || ch == '_' || ch == '.' ||
           ch == '+';
  });
}

// Keys the batch sets itself: a collection may not give them.
void refuse_own_keys(const json& j, const std::string& where, const std::string& file) {
  for (const char* key : {"name", "output"})
    if (j.contains(key))
      throw ConfigError(fmt::format(
          "{}: {}.{}: the batch names every puzzle and gives it its own folder (ROOT/out/NAME); "
          "remove the key (`sherd batch -o DIR` moves them all)",
          file, where, key));
}

struct Variant {
  std::string name;
  json overrides;
};

std::vector<Variant> read_variants(const json& j, const std::string& where,
                                   const std::string& file) {
  if (!j.is_array() || j.empty())
    throw ConfigError(
        fmt::format("{}: {} must be a list of variants, e.g. [{{\"name\": \"9\", \"pattern\": "
                    "{{\"pieces\": 9}}}}, {{\"name\": \"16\", \"pattern\": {{\"pieces\": 16}}}}]",
                    file, where));
  std::vector<Variant> out;
  for (std::size_t i = 0; i < j.size(); ++i) {
    const json& v = j[i];
    const std::string at = fmt::format("{}[{}]", where, i);
    if (!v.is_object() || !v.contains("name") || !v["name"].is_string() ||
        !good_name(v["name"].get<std::string>()))
      throw ConfigError(
          fmt::format("{}: {}: a variant is an object with a \"name\" of letters, digits, - _ . "
                      "+ (e.g. \"16\") and the puzzle keys it changes",
                      file, at));
    Variant var{v["name"].get<std::string>(), v};
    var.overrides.erase("name");
    refuse_own_keys(var.overrides, at, file);
    for (const auto& seen : out)
      if (seen.name == var.name)
        throw ConfigError(fmt::format(
            "{}: {}: a second variant named \"{}\"; give each its own name", file, at, var.name));
    out.push_back(std::move(var));
  }
  return out;
}

// A path a puzzle configuration names, absolute from the collection folder (the
// configurations the batch writes live elsewhere).
void absolute_path_key(json& config, const char* section, const char* key, const fs::path& dir) {
  if (!config.contains(section) || !config[section].is_object()) return;
  json& v = config[section][key];
  if (v.is_string() && !v.get<std::string>().empty() &&
      fs::path(v.get<std::string>()).is_relative())
    v = (dir / v.get<std::string>()).lexically_normal().string();
  else if (v.is_null())
    config[section].erase(key);
}

json read_json_file(const fs::path& file) {
  std::ifstream in(file);
  if (!in) throw InputError(fmt::format("{}: cannot open it", file.string()));
  try {
    return json::parse(in);
  } catch (const json::parse_error& e) {
    throw ConfigError(fmt::format("{}: not valid JSON: {}", file.string(), e.what()));
  }
}

}  // namespace

const std::vector<std::string>& scan_extensions() {
  static const std::vector<std::string> exts = {".stl", ".obj", ".ply", ".off", ".glb", ".gltf"};
  return exts;
}

Collection read_collection(const fs::path& dir_in, const fs::path& output) {
  Collection c;
  c.dir = fs::absolute(dir_in).lexically_normal();
  if (!fs::is_directory(c.dir))
    throw InputError(fmt::format(
        "{}: no such folder; a collection is a folder of scans with an optional collection.json",
        dir_in.string()));
  const fs::path file = c.dir / "collection.json";
  const std::string fname = file.string();
  json spec = fs::exists(file) ? read_json_file(file) : json::object();
  if (!spec.is_object()) throw ConfigError(fmt::format("{}: must be a JSON object {{...}}", fname));
  for (const auto& [key, value] : spec.items())
    if (key != "about" && key != "defaults" && key != "variants" && key != "scans" &&
        key != "output")
      throw ConfigError(fmt::format(
          "{}: unknown key \"{}\": use \"defaults\", \"variants\", \"scans\", \"output\" or "
          "\"about\"",
          fname, key));
  json defaults = spec.value("defaults", json::object());
  if (!defaults.is_object())
    throw ConfigError(fmt::format("{}: defaults must be an object of puzzle keys", fname));
  refuse_own_keys(defaults, "defaults", fname);
  if (defaults.contains("input"))
    throw ConfigError(fmt::format(
        "{}: defaults.input: every scan has its own input; give it in scans.NAME.input", fname));
  std::vector<Variant> variants;
  if (spec.contains("variants")) variants = read_variants(spec["variants"], "variants", fname);
  json scans = spec.value("scans", json::object());
  if (!scans.is_object())
    throw ConfigError(
        fmt::format("{}: scans must be an object: scan name -> its puzzle keys, e.g. {{\"bunny\": "
                    "{{\"mesh\": {{\"up\": \"y\"}}}}}}",
                    fname));

  fs::path root = output;
  if (root.empty() && spec.contains("output")) {
    if (!spec["output"].is_string() || spec["output"].get<std::string>().empty())
      throw ConfigError(fmt::format("{}: output must be a folder name", fname));
    root = c.dir / spec["output"].get<std::string>();
  }
  c.layout.root = fs::absolute(root.empty() ? c.dir : root).lexically_normal();

  // The scans: every scan file in the folder, and every entry of "scans" with an "input".
  std::map<std::string, fs::path> found;
  for (const auto& e : fs::directory_iterator(c.dir)) {
    if (!is_scan_file(e)) continue;
    const std::string stem = e.path().stem().string();
    if (found.count(stem))
      throw InputError(fmt::format("{}: two scans named \"{}\" ({} and {}); rename one",
                                   c.dir.string(), stem, found[stem].filename().string(),
                                   e.path().filename().string()));
    found[stem] = e.path();
  }
  for (const auto& [name, entry] : scans.items()) {
    const std::string where = "scans." + name;
    if (!entry.is_object())
      throw ConfigError(fmt::format("{}: {} must be an object of puzzle keys", fname, where));
    if (!good_name(name))
      throw ConfigError(fmt::format(
          "{}: {}: a scan's name is letters, digits, - _ . + (it names folders)", fname, where));
    if (entry.contains("input")) {
      if (!entry["input"].is_string())
        throw ConfigError(fmt::format("{}: {}.input must be a file name", fname, where));
      fs::path in = c.dir / entry["input"].get<std::string>();
      if (!fs::exists(in))
        throw InputError(fmt::format("{}: {}.input: {}: no such file", fname, where, in.string()));
      found[name] = in.lexically_normal();
    } else if (!found.count(name)) {
      throw InputError(
          fmt::format("{}: {}: no scan file {}.* in {}; add \"input\": \"FILE\" to the entry",
                      fname, where, name, c.dir.string()));
    }
  }
  if (found.empty())
    throw InputError(fmt::format(
        "{}: no scans (files ending {}), and collection.json names none; put the scans in the "
        "folder",
        c.dir.string(), fmt::join(scan_extensions(), " ")));

  for (const auto& [scan, input] : found) {
    if (!good_name(scan))
      throw InputError(fmt::format(
          "{}: \"{}\" is not a usable puzzle name: rename the file to letters, digits, - _ . +",
          input.string(), scan));
    json overrides = scans.value(scan, json::object());
    overrides.erase("input");
    std::vector<Variant> own = variants;
    if (overrides.contains("variants")) {
      own = read_variants(overrides["variants"], "scans." + scan + ".variants", fname);
      overrides.erase("variants");
    }
    refuse_own_keys(overrides, "scans." + scan, fname);
    if (own.empty()) own.push_back({"", json::object()});
    for (const Variant& v : own) {
      BatchPuzzle p;
      p.scan = scan;
      p.variant = v.name;
      p.name = v.name.empty() ? scan : scan + "-" + v.name;
      p.input = input;
      json config = defaults;
      config.merge_patch(overrides);
      config.merge_patch(v.overrides);
      config["name"] = p.name;
      config["input"] = input.string();
      config["output"] = c.layout.puzzle_dir(p.name).string();
      absolute_path_key(config, "magnets", "points", c.dir);
      absolute_path_key(config, "print", "profile", c.dir);
      const std::string source = v.name.empty()
                                     ? fmt::format("{} (scan {})", fname, scan)
                                     : fmt::format("{} (scan {}, variant {})", fname, scan, v.name);
      json resolved = resolve_config(config, c.dir, source).values;
      resolved.erase("output");
      resolved["input"] = file_checksum(input);
      p.checksum = text_checksum(resolved.dump());
      p.config = std::move(config);
      c.puzzles.push_back(std::move(p));
    }
  }
  return c;
}

void write_batch_plan(const Collection& c) {
  json list = json::array();
  fs::create_directories(c.layout.config("x").parent_path());
  for (const BatchPuzzle& p : c.puzzles) {
    write_text_atomic(c.layout.config(p.name), p.config.dump(2) + "\n");
    list.push_back({{"name", p.name},
                    {"scan", p.scan},
                    {"variant", p.variant},
                    {"input", p.input.string()},
                    {"checksum", p.checksum}});
  }
  json plan = {{"collection", c.dir.string()}, {"puzzles", list}};
  write_text_atomic(c.layout.puzzles_json(), plan.dump(2) + "\n");
}

Collection read_batch_plan(const BatchLayout& layout) {
  const json plan = read_json_file(layout.puzzles_json());
  Collection c;
  c.layout = layout;
  c.dir = plan.value("collection", "");
  for (const json& e : plan.value("puzzles", json::array())) {
    BatchPuzzle p;
    p.name = e.value("name", "");
    p.scan = e.value("scan", "");
    p.variant = e.value("variant", "");
    p.input = e.value("input", "");
    p.checksum = e.value("checksum", "");
    if (p.name.empty())
      throw InputError(fmt::format("{}: a puzzle without a name; run `sherd batch` again",
                                   layout.puzzles_json().string()));
    c.puzzles.push_back(std::move(p));
  }
  return c;
}

std::string needs_run(const BatchPuzzle& p, const BatchLayout& layout) {
  const fs::path status_file = layout.status(p.name);
  if (!fs::exists(status_file)) return "never run";
  json status;
  try {
    status = read_json_file(status_file);
  } catch (const Error&) {
    return "its status file is unreadable";
  }
  const std::string last = status.value("status", "");
  if (last != "ok") return fmt::format("its last run ended {}", last.empty() ? "unknown" : last);
  if (status.value("checksum", "") != p.checksum) return "its configuration or scan changed";
  const fs::path out = layout.puzzle_dir(p.name);
  if (!fs::exists(out / "manifest.json")) return "its manifest.json is missing";
  json manifest;
  try {
    manifest = read_json_file(out / "manifest.json");
  } catch (const Error&) {
    return "its manifest.json is unreadable";
  }
  for (const char* part : {"pieces", "core"})
    for (const json& piece : manifest.value(part, json::array()))
      if (piece.contains("stl_checksum") && !fs::exists(out / piece.value("stl", "")))
        return fmt::format("{} is missing", piece.value("stl", ""));
  return "";
}

}  // namespace sherd
