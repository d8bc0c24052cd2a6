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
  }
  return Mat3{};
}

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
                                    opt.up == Axis::X   ? "x"
                                    : opt.up == Axis::Y ? "y"
                                                        : "z"));
  f.scale = opt.height / box.size().z;
  f.centre = opt.centre ? *opt.centre : box.centre() * f.scale;
  for (Vec3& v : f.mesh.vertices) v = v * f.scale - f.centre;
  return f;
}

Axis parse_axis(std::string text) {
  std::transform(text.begin(), text.end(), text.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  std::string axis = !text.empty() && text[0] == '+' ? text.substr(1) : text;
  if (axis == "x") return Axis::X;
  if (axis == "y") return Axis::Y;
  if (axis == "z") return Axis::Z;
  throw ConfigError(fmt::format(
      "mesh.up = \"{}\" is not an axis; use x, y or z (the scan's up direction)", text));
}

}  // namespace sherd
