// Point clouds by hand: assimp refuses an OFF of points ("no valid faces") and
// misreads some binary PLY point sets, so the few formats scanners write are
// parsed here.
#include "sherd/mesh/read_points.h"

#include <fmt/format.h>

#include <algorithm>
#include <bit>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>

#include "sherd/base/errors.h"

namespace sherd {
namespace {

std::string lower_extension(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

void keep_finite(std::vector<Vec3>& out, double x, double y, double z) {
  if (std::isfinite(x) && std::isfinite(y) && std::isfinite(z)) out.push_back({x, y, z});
}

InputError corrupt(const std::filesystem::path& path, const std::string& why) {
  return InputError(fmt::format("{}: cannot read the points ({}); export it as PLY, OFF or XYZ",
                                path.string(), why));
}

// The next line that is neither blank nor a # comment.
bool content_line(std::istream& in, std::string& line) {
  while (std::getline(in, line)) {
    auto hash = line.find('#');
    if (hash != std::string::npos) line.resize(hash);
    if (line.find_first_not_of(" \t\r") != std::string::npos) return true;
  }
  return false;
}

std::vector<Vec3> read_off(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::string line;
  if (!content_line(in, line)) return {};
  std::istringstream head(line);
  std::string magic;
  head >> magic;
  if (magic.size() < 3 || magic.substr(magic.size() - 3) != "OFF") return {};
  long long nv = -1, nf = -1;
  if (!(head >> nv)) {
    if (!content_line(in, line)) throw corrupt(path, "no vertex count");
    std::istringstream counts(line);
    counts >> nv >> nf;
  } else {
    head >> nf;
  }
  if (nv < 0 || nf < 0) throw corrupt(path, "bad vertex or face count");
  if (nf > 0) return {};
  std::vector<Vec3> out;
  out.reserve(static_cast<std::size_t>(nv));
  for (long long i = 0; i < nv && content_line(in, line); ++i) {
    std::istringstream v(line);
    double x = 0, y = 0, z = 0;
    if (!(v >> x >> y >> z)) throw corrupt(path, fmt::format("vertex {} is not x y z", i + 1));
    keep_finite(out, x, y, z);
  }
  return out;
}

// Lines of numbers (OBJ "v x y z" or bare "x y z ..."); any face or line element: not points.
std::vector<Vec3> read_text_points(const std::filesystem::path& path, bool obj) {
  std::ifstream in(path);
  std::string line;
  std::vector<Vec3> out;
  while (content_line(in, line)) {
    std::istringstream s(line);
    if (obj) {
      std::string tag;
      s >> tag;
      if (tag == "f" || tag == "l") return {};
      if (tag != "v") continue;
    }
    double x = 0, y = 0, z = 0;
    if (s >> x >> y >> z)
      keep_finite(out, x, y, z);
    else if (!obj)
      return {};  // not a list of points
  }
  return out;
}

struct PlyProperty {
  std::string name, type;
  bool list = false;
};

std::size_t ply_size(const std::string& type) {
  if (type == "char" || type == "uchar" || type == "int8" || type == "uint8") return 1;
  if (type == "short" || type == "ushort" || type == "int16" || type == "uint16") return 2;
  if (type == "int" || type == "uint" || type == "float" || type == "int32" || type == "uint32" ||
      type == "float32")
    return 4;
  if (type == "double" || type == "float64") return 8;
  return 0;
}

double ply_value(const char* p, const std::string& type, bool swap) {
  char b[8];
  const std::size_t n = ply_size(type);
  std::memcpy(b, p, n);
  if (swap) std::reverse(b, b + n);
  auto as = [&b](auto v) {
    std::memcpy(&v, b, sizeof v);
    return static_cast<double>(v);
  };
  if (type == "float" || type == "float32") return as(float{});
  if (type == "double" || type == "float64") return as(double{});
  if (type == "char" || type == "int8") return as(std::int8_t{});
  if (type == "uchar" || type == "uint8") return as(std::uint8_t{});
  if (type == "short" || type == "int16") return as(std::int16_t{});
  if (type == "ushort" || type == "uint16") return as(std::uint16_t{});
  if (type == "int" || type == "int32") return as(std::int32_t{});
  return as(std::uint32_t{});
}

std::vector<Vec3> read_ply(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::string line, format;
  if (!std::getline(in, line) || line.rfind("ply", 0) != 0) return {};
  long long vertices = -1;
  bool faces = false, vertex_first = true;
  std::vector<PlyProperty> props;
  std::string element;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::istringstream s(line);
    std::string word;
    s >> word;
    if (word == "format") {
      s >> format;
    } else if (word == "element") {
      long long count = 0;
      s >> element >> count;
      if (element == "vertex")
        vertices = count;
      else if (vertices < 0 && count > 0)
        vertex_first = false;
      else if ((element == "face" || element == "tristrips") && count > 0)
        faces = true;
    } else if (word == "property" && element == "vertex") {
      PlyProperty p;
      s >> p.type;
      if (p.type == "list") throw corrupt(path, "a list property on the vertices");
      s >> p.name;
      if (ply_size(p.type) == 0) throw corrupt(path, "unknown property type " + p.type);
      props.push_back(p);
    } else if (word == "end_header") {
      break;
    }
  }
  if (faces || vertices <= 0) return {};
  if (!vertex_first) throw corrupt(path, "elements before the vertices");
  int ix = -1, iy = -1, iz = -1;
  for (std::size_t i = 0; i < props.size(); ++i) {
    if (props[i].name == "x") ix = static_cast<int>(i);
    if (props[i].name == "y") iy = static_cast<int>(i);
    if (props[i].name == "z") iz = static_cast<int>(i);
  }
  if (ix < 0 || iy < 0 || iz < 0) throw corrupt(path, "the vertices have no x, y and z");
  std::vector<Vec3> out;
  out.reserve(static_cast<std::size_t>(vertices));
  if (format == "ascii") {
    for (long long i = 0; i < vertices; ++i) {
      std::vector<double> v(props.size());
      for (double& x : v)
        if (!(in >> x)) throw corrupt(path, fmt::format("vertex {} is short", i + 1));
      keep_finite(out, v[ix], v[iy], v[iz]);
    }
    return out;
  }
  const bool big = format == "binary_big_endian";
  if (!big && format != "binary_little_endian") throw corrupt(path, "unknown format " + format);
  const bool swap = big == (std::endian::native == std::endian::little);
  std::vector<std::size_t> offset(props.size());
  std::size_t stride = 0;
  for (std::size_t i = 0; i < props.size(); ++i)
    offset[i] = stride, stride += ply_size(props[i].type);
  std::vector<char> rec(stride);
  for (long long i = 0; i < vertices; ++i) {
    if (!in.read(rec.data(), static_cast<std::streamsize>(stride)))
      throw corrupt(path, fmt::format("the file ends at vertex {} of {}", i + 1, vertices));
    auto at = [&](int k) { return ply_value(rec.data() + offset[k], props[k].type, swap); };
    keep_finite(out, at(ix), at(iy), at(iz));
  }
  return out;
}

}  // namespace

std::vector<Vec3> read_points(const std::filesystem::path& path) {
  const std::string ext = lower_extension(path);
  if (ext == ".off") return read_off(path);
  if (ext == ".ply") return read_ply(path);
  if (ext == ".obj") return read_text_points(path, true);
  if (ext == ".xyz" || ext == ".pts" || ext == ".txt" || ext == ".asc")
    return read_text_points(path, false);
  return {};
}

}  // namespace sherd
