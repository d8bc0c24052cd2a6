#include "sherd/scad/literals.h"

#include <fmt/format.h>

#include "sherd/scad/escape.h"

namespace sherd {
namespace {

std::string number(double x) { return scad_number(x, kHoleDigits); }

}  // namespace

std::string holes_scad(const std::vector<HoleCylinder>& holes, const std::string& radius_name,
                       double named_radius) {
  std::string s = "[";
  for (std::size_t i = 0; i < holes.size(); ++i) {
    const HoleCylinder& h = holes[i];
    s += fmt::format(
        "{}[[{}, {}, {}], {}, {}, {}, [{}, {}, {}]]", i ? ",\n  " : "", number(h.axis.x),
        number(h.axis.y), number(h.axis.z), number(h.r0), number(h.r1),
        !radius_name.empty() && h.radius == named_radius ? radius_name : number(h.radius),
        number(h.origin.x), number(h.origin.y), number(h.origin.z));
  }
  return s + "]";
}

std::string paper_holes_scad(const std::vector<PaperHole>& holes) {
  std::string s = "[";
  for (std::size_t i = 0; i < holes.size(); ++i) {
    const PaperHole& h = holes[i];
    s += fmt::format("{}[[{}, {}, {}], {}, {}, {}]", i ? ",\n  " : "", number(h.axis.x),
                     number(h.axis.y), number(h.axis.z), number(h.radius), number(h.offset),
                     number(h.length));
  }
  return s + "]";
}

std::string solids_scad(const std::vector<TriMesh>& solids, int digits) {
  std::string s = "[";
  for (std::size_t i = 0; i < solids.size(); ++i) {
    const TriMesh& m = solids[i];
    s += i ? ",\n  [[" : "[[";
    for (std::size_t k = 0; k < m.vertices.size(); ++k)
      s += fmt::format("{}[{}, {}, {}]", k ? ", " : "", scad_number(m.vertices[k].x, digits),
                       scad_number(m.vertices[k].y, digits), scad_number(m.vertices[k].z, digits));
    s += "], [";
    for (std::size_t k = 0; k < m.triangles.size(); ++k)  // reversed: OpenSCAD wants clockwise
      s += fmt::format("{}[{}, {}, {}]", k ? ", " : "", m.triangles[k][0], m.triangles[k][2],
                       m.triangles[k][1]);
    s += "]]";
  }
  return s + "]";
}

}  // namespace sherd
