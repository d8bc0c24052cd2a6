#pragma once

#include <optional>
#include <string>
#include <unordered_set>
#include <vector>

#include "sherd/mesh/mesh.h"
#include "sherd/mesh/raycast.h"
#include "sherd/puzzle/magnets.h"

namespace sherd {

//! What the mesh says about one planned piece hole.
struct HoleMeasure {
  double designed_volume =
      0;  //!< mm³: the hole prism within the shell (what the hole should remove)
  double removed_volume = 0;  //!< mm³: shell minus piece, measured around the hole
  double nominal_volume = 0;  //!< mm³: pi r² (r1 - axis face), for the report
  double edge_distance = 0;   //!< mm from the rim to the nearest fracture wall
  double skin = 0;            //!< mm of piece material beyond the bottom, on the axis
  double depth = -1;       //!< mm from the face (the shell, on the axis) to the bottom, as printed
  int open_rim_lines = 0;  //!< lines just outside the rim with no piece material (a breakout)
  double core_offset =
      -1;  //!< mm between this hole's axis and the nearest core hole's, at the face; -1 = none
  bool found = false;  //!< removed within the volume tolerance of designed
};

//! The magnet checks of one piece.
struct MagnetCheck {
  std::string name;
  int planned = 0, found = 0;
  std::vector<HoleMeasure> holes;
  std::size_t unexplained_vertices = 0;  //!< vertices on no shell face, wall or planned hole
  std::vector<std::string> problems;     //!< one line each; empty when the piece passes
  bool ok() const { return problems.empty(); }
};

//! Exact positions (bit for bit), for "is this one of those points".
class PointSet {
 public:
  explicit PointSet(const std::vector<Vec3>& points);
  bool contains(const Vec3& p) const;

 private:
  struct Hash {
    std::size_t operator()(const Vec3& p) const;
  };
  struct Same {
    bool operator()(const Vec3& a, const Vec3& b) const {
      return a.x == b.x && a.y == b.y && a.z == b.z;
    }
  };
  std::unordered_set<Vec3, Hash, Same> points_;
};

//! Tolerances of check_magnets.
struct MagnetCheckOptions {
  double volume_tolerance = 0.01;   //!< relative, removed vs designed
  double axis_tolerance = 0.05;     //!< mm, piece vs core hole axis at the piece face
  double surface_tolerance = 1e-3;  //!< mm, a vertex "on" the shell or a wall
  //! Regions (centre, radius) where other features (the engraved number) may add vertices.
  std::vector<std::pair<Vec3, double>> allowed;
  //! clearance_at_origin of the shell, when the caller has it (one query for
  //! every piece); unset: check_magnets asks once per piece.
  std::optional<double> shell_clearance_at_origin;
  //! The shell's vertex positions, when the caller has them: a piece vertex
  //! that is one of them lies on the shell without a closest-point query.
  const PointSet* shell_vertices = nullptr;
  //! Outlines of the sectors whose loose parts the piece took (pattern.adopt):
  //! their fracture walls bound it too.
  std::vector<std::vector<Vec3>> also_in;
  //! A box of a loose part handed over (pattern.adopt): its outline (unit vectors,
  //! counter-clockwise seen from outside) between radii r0 and r1 from O.
  struct Box {
    std::vector<Vec3> outline;
    double r0 = 0, r1 = 0;
  };
  //! The boxes of the parts the piece gave or took: the donor is cut by their faces, and a
  //! corner of one may touch its main body.
  std::vector<Box> boxes;
};

//! Hole volumes measured by line integrals parallel to the hole's axis.
struct HoleVolumes {
  double designed = 0;  //!< mm³ of `before` inside the hole prism
  double removed =
      0;  //!< mm³ of `before` missing from `after` within the prism and a 1 mm ring around it
};

//! What the hole h removed from solid `before` to give solid `after` (both closed
//! meshes): quadrature (interior points only, aligned with the prism's sides) of
//! material lengths along lines parallel to the axis, from r0 - 3 to r1 + 3.
//! before_clearance: clearance_at_origin(before), if known.
HoleVolumes measure_hole(const Bvh& before, const Bvh& after, const HoleCylinder& h, int sides,
                         std::optional<double> before_clearance = std::nullopt);

//! Checks a rendered piece against its planned holes: count, removed volume
//! (line integrals of shell minus piece over the hole's cross-section and a
//! 1 mm ring around it, so the hole-free piece need not be rendered), margin
//! from the fracture walls, skin, a core hole on the same axis, and no
//! vertices unexplained by shell, walls (kerf) or planned holes.
MagnetCheck check_magnets(const std::string& name, const TriMesh& piece, const Bvh& shell,
                          const std::vector<Vec3>& outline, double kerf,
                          const std::vector<HoleCylinder>& holes,
                          const std::vector<HoleCylinder>& core_holes, const MagnetOptions& opt,
                          const MagnetCheckOptions& check = {});

//! Problems of core holes: opening into the spindle hole or crossing a section cut.
//! How much deeper than the magnet's height plus clearance a hole may be, mm:
//! beyond it the magnet sits too far behind its face to hold across the gap.
inline constexpr double kDepthTolerance = 0.5;

//! Depth of every core hole as printed: along its axis, from the core's surface
//! (before the holes) down to the material of the rendered core; -1 where the
//! axis finds no hole.
std::vector<double> core_hole_depths(const std::vector<HoleCylinder>& core_holes,
                                     const TriMesh& core_surface, const TriMesh& core);

std::vector<std::string> check_core_holes(const std::vector<HoleCylinder>& core_holes,
                                          const MagnetOptions& opt);

}  // namespace sherd
