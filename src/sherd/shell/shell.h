#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "sherd/mesh/mesh.h"

namespace sherd {

//! How to solidify a scan into shell and core.
struct ShellOptions {
  double thickness = 10;   //!< wall thickness t of the shell, mm
  double clearance = 0.5;  //!< gap between the shell's inner face and the core, mm
  double voxel =
      0;  //!< level-set voxel, mm; 0 = auto: min(t / 10, diagonal / 150), at least diagonal / 1500
  double adaptivity = 0;            //!< OpenVDB meshing adaptivity in [0, 1]; 0 = uniform quads
  bool keep_largest_cavity = true;  //!< drop isolated inner pockets (a thick handle stays solid)
  //! The level-set surfaces (inner, core; the outer one when it is a level set too) are
  //! simplified so that the level set stays within this many mm of them (simplify_closed): at
  //! 1 mm voxels a level set has ~700 k triangles on an urn, far more than a 10 mm wall needs.
  //! 0 = keep every voxel's triangles.
  double simplify_error = 0.05;
  //! Voxel of the offsets (inner, core) of a clean scan, mm; 0 = `voxel`. A coarser one for a
  //! first look (the star core's rays need no finer core than their spacing); the outer wall
  //! keeps the scan's triangles either way, and a surface told by its winding number uses `voxel`.
  double offset_voxel = 0;
  //! Tell inside from outside by the winding number even for a clean manifold: a scan of several
  //! closed parts (limbs through a body) is their union, which a flood fill gets wrong.
  bool by_winding_number = false;
};

//! The open mouth of a vessel: the scan's remaining boundary loop.
struct MouthLoop {
  std::vector<Vec3> points;  //!< the loop in the scan's boundary order
  Vec3 centre;               //!< centroid of the loop
  Vec3 normal;               //!< unit normal of the loop's plane, pointing out of the solid
  double radius = 0;         //!< largest distance of a loop point from the centre
};

//! The mouth around `loop` (a boundary loop of `mesh`, in its half-edge order), its normal out
//! of the solid: from the loop's winding, turned when most of the mesh lies on the side it faces.
MouthLoop describe_mouth(const TriMesh& mesh, const std::vector<std::uint32_t>& loop);

//! Offset surfaces from which OpenSCAD makes shell and core.
struct ShellSurfaces {
  TriMesh outer;  //!< closed outer solid at scan resolution; an open mouth capped by a fan
  TriMesh
      inner;  //!< level set at -t, closed, outward; at an open mouth it pokes out through the cap
  TriMesh core;  //!< level set at -(t + clearance); at an open mouth clip it below the mouth plane
  std::optional<MouthLoop> mouth;  //!< set when the scan was open
  double voxel = 0;                //!< the voxel used, mm
  double deepest = 0;              //!< largest interior distance seen (at least t + clearance), mm
  bool by_winding_number =
      false;  //!< inside told by the winding number; `outer` is then its level set too
};

//! Shell surfaces of a closed triangle soup whose inside OpenVDB's flood fill
//! cannot find (self-intersecting or overlapping parts, non-manifold edges):
//! the outer surface is the zero level set of the unsigned distance signed by
//! the generalized winding number, and the offsets are those of that closed
//! surface. No mouth. make_shell_surfaces falls back to it by itself.
ShellSurfaces winding_shell_surfaces(const TriMesh& soup, const ShellOptions& opt);

//! The part (of those connected through shared edges) with the largest volume.
TriMesh largest_part(const TriMesh& mesh);

//! Boundary loops (edges used by one triangle) of a welded mesh, each in the
//! direction its triangle traverses it.
std::vector<std::vector<std::uint32_t>> boundary_loops(const TriMesh& mesh);

//! A copy with every open boundary loop closed by a fan around its centroid
//! (a scan's mouth capped), for inside tests.
TriMesh capped_copy(const TriMesh& mesh);

//! The voxel make_shell_surfaces uses for this mesh and options.
double shell_voxel(const TriMesh& scan_outer, const ShellOptions& opt);
//! The same for a model whose bounding box has this diagonal (mm).
double shell_voxel(double diagonal, const ShellOptions& opt);

//! Solidifies a scan's outer surface: closed, or open along exactly one loop
//! (the mouth; fill scanning holes first with repair_scan). The cavity is the
//! level set at -t of the signed distance of the solid extended through the
//! mouth by a prism along the mouth's normal, so shell = outer - inner leaves
//! the mouth open with a rim of width t, and thin parts (thinner than 2t) stay
//! solid. Throws ConfigError for bad options, GeometryError for a scan with
//! several open loops or a thickness too large (naming the largest that works).
//! `as_scanned`, when given, is the scan before its repair (every part, its own
//! orientation): where the repaired mesh's inside is told by its winding number (a
//! closed scan with non-manifold edges the repair could not clean), the winding number
//! of the scan as it came is tried too and the deeper solid kept, since a repair that
//! cuts non-manifold fans apart and re-orients what is left can turn a scan that was
//! consistently oriented into one whose winding number encloses nothing.
ShellSurfaces make_shell_surfaces(const TriMesh& scan_outer, const ShellOptions& opt,
                                  const TriMesh* as_scanned = nullptr);

//! Whether make_shell_surfaces tells this scan's inside by its winding number from the start
//! (non-manifold edges, or opt.by_winding_number): its surfaces then come at the scan's voxel
//! whatever opt.offset_voxel says.
bool goes_by_winding_number(const TriMesh& scan_outer, const ShellOptions& opt);

//! make_shell_surfaces with the core cut to what O sees (the origin; star_shaped_core with rays
//! 2 voxels apart and `max_slope_deg`): a core part O does not see directly (a limb, an ear,
//! an overhang a piece would wrap around) or a flank steeper than max_slope_deg becomes shell,
//! and the inner face is the cut core grown by the clearance, so the clearance holds all over.
//! A core that O sees whole (less than 0.2 % cut) or that does not hold O is kept as
//! make_shell_surfaces gives it. The cut's note, or why the core was kept, goes to `notes`.
//! `as_scanned` as for make_shell_surfaces.
ShellSurfaces star_shell_surfaces(const TriMesh& scan_outer, const ShellOptions& opt,
                                  double max_slope_deg, std::vector<std::string>& notes,
                                  const TriMesh* as_scanned = nullptr);

//! The core of a mesh that is already a hollow shell (a vessel modelled with
//! its wall, O at the origin inside its cavity): the wall's faces that look
//! towards O bound the cavity, open at the mouth; the core is the level set
//! at -clearance of that cavity extended through its mouth (clip it below the
//! mouth plane, as for a solidified scan). `outer` is the shell itself,
//! `inner` is left empty. Nothing when the faces looking at O enclose no
//! cavity (O in the material, or not a vessel seen from O).
std::optional<ShellSurfaces> cavity_core_surfaces(const TriMesh& shell, double clearance,
                                                  double voxel);

//! The outer side of a closed thin-walled hollow shell seen from O in its
//! cavity (a hollowed bust open at its base, a pot scanned inside and out):
//! the largest part of the faces but those O sees (the inner face: a face
//! looking towards O behind another, a handle's side facing the body, stays),
//! every open loop but
//! the longest (the mouth, where the outer side meets the rim) capped. An open
//! scan of the outer wall, as the paper solidifies. Nothing when those faces
//! have no mouth (O in the material: a relief, a solid) or, capped, do not
//! hold O.
std::optional<TriMesh> outer_side(const TriMesh& shell);

}  // namespace sherd
