#include "sherd/fracture/pattern_io.h"

#include <fmt/format.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>

#include "sherd/base/cancel.h"
#include "sherd/base/errors.h"
#include "sherd/fracture/sphere.h"

namespace sherd {
namespace {

using nlohmann::json;

json vec_json(const Vec3& v) { return json::array({v.x, v.y, v.z}); }

// Reads fields of one JSON document, throwing InputError "<source>: <field> ...".
class Reader {
 public:
  explicit Reader(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void fail(const std::string& field, const std::string& problem) const {
    throw InputError(fmt::format("{}: {} {}", source_, field, problem));
  }

  const json& member(const json& object, const std::string& name, const std::string& field) const {
    if (!object.is_object()) fail(field.empty() ? "top level" : field, "must be a JSON object");
    auto it = object.find(name);
    if (it == object.end()) fail(field.empty() ? name : field + "." + name, "is missing");
    return *it;
  }

  double number(const json& j, const std::string& field) const {
    if (!j.is_number()) fail(field, "must be a number");
    const double v = j.get<double>();
    if (!std::isfinite(v)) fail(field, "must be finite");
    return v;
  }

  Vec3 vec(const json& j, const std::string& field) const {
    if (!j.is_array() || j.size() != 3) fail(field, "must be an array of 3 numbers [x, y, z]");
    return {number(j[0], field + "[0]"), number(j[1], field + "[1]"), number(j[2], field + "[2]")};
  }

  Vec3 unit_vec(const json& j, const std::string& field) const {
    const Vec3 v = vec(j, field);
    if (std::abs(norm(v) - 1) > 1e-6)
      fail(field, fmt::format("must be a unit vector (its length is {})", norm(v)));
    return v;
  }

 private:
  std::string source_;
};

Fragment fragment_from_json(const json& j, const std::string& field, std::size_t count,
                            const Reader& r) {
  Fragment f;
  const json& outline = r.member(j, "outline", field);
  if (!outline.is_array() || outline.size() < 3)
    r.fail(field + ".outline", "must be an array of at least 3 unit vectors");
  for (std::size_t k = 0; k < outline.size(); ++k)
    f.outline.push_back(r.unit_vec(outline[k], fmt::format("{}.outline[{}]", field, k)));
  f.site = r.unit_vec(r.member(j, "site", field), field + ".site");
  const json& neighbours = r.member(j, "neighbours", field);
  if (!neighbours.is_array()) r.fail(field + ".neighbours", "must be an array of fragment indices");
  for (std::size_t k = 0; k < neighbours.size(); ++k) {
    const json& n = neighbours[k];
    if (!n.is_number_integer() || n.get<long long>() < 0 || n.get<unsigned long long>() >= count)
      r.fail(fmt::format("{}.neighbours[{}]", field, k),
             fmt::format("must be a fragment index from 0 to {}", count - 1));
    f.neighbours.push_back(n.get<int>());
  }
  return f;
}

}  // namespace

json pattern_to_json(const Pattern& pattern) {
  json rotation = json::array();
  for (const auto& row : pattern.rotation.m) rotation.push_back({row[0], row[1], row[2]});
  json fragments = json::array();
  const int count = static_cast<int>(pattern.fragments.size());
  for (int i = 0; i < count; ++i) {
    const Fragment& f = pattern.fragments[i];
    json outline = json::array();
    for (const Vec3& v : f.outline) outline.push_back(vec_json(v));
    fragments.push_back({{"piece", piece_name(i, count)},
                         {"outline", std::move(outline)},
                         {"site", vec_json(f.site)},
                         {"neighbours", f.neighbours},
                         {"area", spherical_polygon_area(f.outline)}});
  }
  return {{"kind", pattern.kind},
          {"seed", pattern.seed},
          {"rotation", std::move(rotation)},
          {"parameters", pattern.parameters.is_null() ? json::object() : pattern.parameters},
          {"fragments", std::move(fragments)}};
}

Pattern pattern_from_json(const json& j, const std::string& source_name) {
  const Reader r(source_name);
  Pattern p;
  const json& kind = r.member(j, "kind", "");
  if (!kind.is_string()) r.fail("kind", "must be a string such as \"voronoi\"");
  p.kind = kind.get<std::string>();
  const json& seed = r.member(j, "seed", "");
  if (!seed.is_number_unsigned() && !(seed.is_number_integer() && seed.get<long long>() >= 0))
    r.fail("seed", "must be a non-negative integer");
  p.seed = seed.get<std::uint64_t>();
  const json& rotation = r.member(j, "rotation", "");
  if (!rotation.is_array() || rotation.size() != 3)
    r.fail("rotation", "must be 3 rows of 3 numbers");
  for (int i = 0; i < 3; ++i) {
    const Vec3 row = r.vec(rotation[i], fmt::format("rotation[{}]", i));
    for (int k = 0; k < 3; ++k) p.rotation.m[i][k] = row[k];
  }
  p.parameters = r.member(j, "parameters", "");
  if (!p.parameters.is_object()) r.fail("parameters", "must be a JSON object");
  const json& fragments = r.member(j, "fragments", "");
  if (!fragments.is_array() || fragments.size() < 2)
    r.fail("fragments", "must be an array of at least 2 fragments");
  for (std::size_t i = 0; i < fragments.size(); ++i)
    p.fragments.push_back(
        fragment_from_json(fragments[i], fmt::format("fragments[{}]", i), fragments.size(), r));
  return p;
}

void write_pattern_json(const Pattern& pattern, const std::filesystem::path& path) {
  // One fragment per line: readable, and diffs stay local.
  const json j = pattern_to_json(pattern);
  std::ostringstream out;
  out << "{\n";
  for (const char* key : {"kind", "seed", "rotation", "parameters"})
    out << "  " << json(key).dump() << ": " << j.at(key).dump() << ",\n";
  out << "  \"fragments\": [\n";
  const json& fragments = j.at("fragments");
  for (std::size_t i = 0; i < fragments.size(); ++i)
    out << "    " << fragments[i].dump() << (i + 1 < fragments.size() ? ",\n" : "\n");
  out << "  ]\n}\n";

  std::filesystem::path tmp = path;
  tmp += ".tmp";
  {
    std::ofstream file;
    {
      std::lock_guard created(cancel::file_mutex());  // none after a stopped run's cleanup
      file.open(tmp, std::ios::binary | std::ios::trunc);
    }
    if (!file)
      throw OutputError(fmt::format("{}: cannot write: {}", tmp.string(), std::strerror(errno)));
    file << out.str();
    file.close();
    if (!file) throw OutputError(fmt::format("{}: write failed (disk full?)", tmp.string()));
  }
  std::error_code ec;
  {
    std::lock_guard renamed(cancel::file_mutex());
    std::filesystem::rename(tmp, path, ec);
  }
  if (ec)
    throw OutputError(
        fmt::format("{}: cannot rename from {}: {}", path.string(), tmp.string(), ec.message()));
}

Pattern read_pattern_json(const std::filesystem::path& path) {
  std::ifstream file(path, std::ios::binary);
  if (!file)
    throw InputError(fmt::format("{}: cannot open: {}", path.string(), std::strerror(errno)));
  json j;
  try {
    j = json::parse(file);
  } catch (const json::parse_error& e) {
    std::string what = e.what();
    const auto pos = what.find("] ");
    throw InputError(fmt::format("{}: not valid JSON: {}", path.string(),
                                 pos == std::string::npos ? what : what.substr(pos + 2)));
  }
  return pattern_from_json(j, path.string());
}

}  // namespace sherd
