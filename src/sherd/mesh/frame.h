#pragma once

#include <optional>
#include <string>

#include "sherd/mesh/mesh.h"

namespace sherd {

//! A coordinate axis of the input scan.
//! The scan's up direction: an axis, or its opposite (a scan that came upside down).
enum class Axis { X, Y, Z, NegX, NegY, NegZ };

//! How to place a scan in the puzzle frame.
struct FrameOptions {
  Axis up = Axis::Z;           //!< the scan's up axis; becomes +z
  double height = 300;         //!< height along z after scaling, mm
  std::optional<Vec3> centre;  //!< sphere centre O in the rotated, scaled mesh (before centring);
                               //!< default: box centre
};

//! A mesh in the puzzle frame: +z up, the sphere centre O at the origin.
struct Framed {
  TriMesh mesh;
  Vec3 centre;   //!< O in the rotated, scaled coordinates (before the translation to the origin)
  double scale;  //!< uniform scale applied after the rotation
};

//! The proper rotation (determinant +1) that takes `up` to +z.
Mat3 up_rotation(Axis up);

//! Rotates `up` to +z, scales uniformly to opt.height and moves O to the
//! origin: p' = scale * R p - centre. Orientation (outward normals) is kept.
//! Throws ConfigError for height <= 0, GeometryError for a flat mesh.
Framed put_in_frame(const TriMesh& mesh, const FrameOptions& opt);

//! Parses "x", "y", "z", "+x", "+y", "+z", "-x", "-y", "-z" (any case); ConfigError for others
//! (field mesh.up).
Axis parse_axis(std::string text);

}  // namespace sherd
