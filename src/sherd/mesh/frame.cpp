#include "sherd/mesh/frame.h"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>

#include "sherd/base/errors.h"
#include "sherd/mesh/measure.h"

namespace sherd {

Mat3 up_rotation(Axis up) {
  switch (up) {
    case Axis::X:  // -90 degrees about y: x -> z, z -> -x
      return Mat3{{{0, 0, -1}, {0, 1, 0}, {1, 0, 0}}};
    case Axis::Y:  // +90 degrees about x: y -> z, z -> -y
      return Mat3{{{1, 0, 0}, {0, 0, -1}, {0, 1, 0}}};
    case Axis::Z:
      break;
    case Axis::NegX:  // +90 degrees about y: -x -> z
      return Mat3{{{0, 0, 1}, {0, 1, 0}, {-1, 0, 0}}};
    case Axis::NegY:  // -90 degrees about x: -y -> z
      return Mat3{{{1, 0, 0}, {0, 0, 1}, {0, -1, 0}}};
    case Axis::NegZ:  // 180 degrees about x: -z -> z
      return Mat3{{{1, 0, 0}, {0, -1, 0}, {0, 0, -1}}};
  }
  return Mat3{};
}

namespace {

const char* axis_name(Axis a) {
  switch (a) {
    case Axis::X:
      return "x";
    case Axis::Y:
      return "y";
    case Axis::Z:
      return "z";
    case Axis::NegX:
      return "-x";
    case Axis::NegY:
      return "-y";
    case Axis::NegZ:
      return "-z";
  }
  return "z";
}

}  // namespace

Framed put_in_frame(const TriMesh& mesh, const FrameOptions& opt) {
  if (!(opt.height > 0) || !std::isfinite(opt.height))
    throw ConfigError(fmt::format("mesh.height = {} must be > 0 (millimetres)", opt.height));
  Mat3 r = up_rotation(opt.up);
  Framed f;
  f.mesh.triangles = mesh.triangles;
  f.mesh.vertices.reserve(mesh.vertices.size());
  for (const Vec3& v : mesh.vertices) f.mesh.vertices.push_back(r * v);
  Box box = bounding_box(f.mesh);
  if (box.empty() || !(box.size().z > 0))
    throw GeometryError(fmt::format("the mesh has no height along its up axis ({}); check mesh.up",
                                    axis_name(opt.up)));
  f.scale = opt.height / box.size().z;
  f.centre = opt.centre ? *opt.centre : box.centre() * f.scale;
  for (Vec3& v : f.mesh.vertices) v = v * f.scale - f.centre;
  return f;
}

Axis parse_axis(std::string text) {
  std::transform(text.begin(), text.end(), text.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  const bool down = !text.empty() && text[0] == '-';
  const std::string axis = !text.empty() && (text[0] == '+' || down) ? text.substr(1) : text;
  if (axis == "x") return down ? Axis::NegX : Axis::X;
  if (axis == "y") return down ? Axis::NegY : Axis::Y;
  if (axis == "z") return down ? Axis::NegZ : Axis::Z;
  throw ConfigError(fmt::format(
      "mesh.up = \"{}\" is not an axis; use x, y or z, or -x, -y or -z for a scan that came "
      "upside down (the scan's up direction)",
      text));
}

}  // namespace sherd
