// Shell surfaces whose core is cut to what O sees (shell.h: star_shell_surfaces).
#include <fmt/format.h>

#include <future>

#include "sherd/base/cancel.h"
#include "sherd/base/errors.h"
#include "sherd/mesh/measure.h"
#include "sherd/shell/decimate.h"
#include "sherd/shell/offset.h"
#include "sherd/shell/radial_offset.h"
#include "sherd/shell/shell.h"
#include "sherd/shell/star_core.h"

namespace sherd {
namespace {

// The steepest core.max_slope (degrees from the rays) for which the inner face is grown along
// the rays: the distance to the core then grows along each ray by at least cos(60°) = 0.5.
constexpr double kRadialOffsetSlope = 60;

}  // namespace

// A piece cut by a cone from O locks onto a core part that O does not see
// directly (a limb, an ear, an overhang: the ray from O leaves the core and
// enters it again): it would have to wrap around it. The core becomes its
// radial kernel and the shell's inner face that kernel grown by the clearance,
// so such parts are shell material. A core that O already sees whole stays.
ShellSurfaces star_shell_surfaces(const TriMesh& scan_outer, const ShellOptions& opt,
                                  double max_slope, std::vector<std::string>& notes,
                                  const TriMesh* as_scanned) {
  const double voxel = shell_voxel(scan_outer, opt);
  // The first look only feeds the cut, whose rays are 2 voxels apart: its offsets at 2 voxels
  // (8 times fewer voxels) and unsimplified; the inner face is grown from the cut core at
  // `voxel`. A core kept as it is comes again at `voxel`.
  ShellOptions first = opt;
  first.simplify_error = 0;
  if (2 * voxel <= opt.thickness / 2) first.offset_voxel = 2 * voxel;
  ShellSurfaces s = [&] {
    if (first.offset_voxel > 0) try {
        return make_shell_surfaces(scan_outer, first, as_scanned);
      } catch (const GeometryError&) {
        // Too thin for a core at 2 voxels: the fine voxel says so, or finds one. A scan told by
        // its winding number had its offsets at the fine voxel already: the same again.
        if (goes_by_winding_number(scan_outer, first)) throw;
      }
    first.offset_voxel = 0;
    return make_shell_surfaces(scan_outer, first, as_scanned);
  }();
  cancel::throw_if_cancelled("prepare");

  const double e = opt.simplify_error;
  auto simplify = [e](TriMesh& m) {
    if (e > 0) m = simplify_closed(m, e);
  };
  // A level-set outer surface (told by the winding number) stays whatever the cut does.
  std::future<void> outer;
  if (s.by_winding_number) outer = std::async(std::launch::async, [&] { simplify(s.outer); });
  auto keep = [&] {  // inner and core as they are
    if (s.voxel > voxel) return make_shell_surfaces(scan_outer, opt, as_scanned);
    std::future<void> inner = std::async(std::launch::async, [&] { simplify(s.inner); });
    simplify(s.core);
    inner.get();
    if (outer.valid()) outer.get();
    return std::move(s);
  };
  const double volume = signed_volume(s.core);
  std::optional<StarCore> star = star_shaped_core(s.core, 2 * voxel, max_slope);
  if (!star) {
    notes.push_back(
        "the core is kept as it is: O does not lie inside it, so it cannot be cut to what O sees");
    return keep();
  }
  const double cut = star->hidden_volume + star->lowered_volume;
  if (cut <= 0.002 * volume) return keep();
  // The inner face is the core as printed (simplified) grown by the clearance: along the cut
  // core's own rays where its flanks lean little enough for the distance to grow along them
  // (the level set of the whole core at `voxel`, simplified again, cost 3 times as much), else
  // as a level set.
  const TriMesh rays = star->core;  // one vertex a ray
  simplify(star->core);
  cancel::throw_if_cancelled("prepare");
  std::optional<TriMesh> grown;
  if (max_slope > 0 && max_slope <= kRadialOffsetSlope)
    grown = radial_offset(rays, star->core, opt.clearance);
  if (!grown) {
    LevelSetOffsets sets = level_set_offsets(star->core, voxel, {-opt.clearance}, opt.adaptivity);
    if (sets.surfaces.empty() || sets.surfaces[0].triangles.empty()) return keep();
    grown = largest_part(sets.surfaces[0]);
  }
  s.inner = std::move(*grown);
  s.core = std::move(star->core);
  s.voxel = voxel;
  simplify(s.inner);
  if (outer.valid()) outer.get();
  notes.push_back(fmt::format(
      "core cut to what O sees: {:.0f} cm³ ({:.0f} %) of it lay behind other parts seen from O "
      "(limbs, overhangs) and {:.0f} cm³ ({:.0f} %) on flanks steeper than core.max_slope = {} "
      "degrees, which pieces would lock onto; that space is now shell (core.star_shaped = false "
      "keeps it)",
      star->hidden_volume / 1000, 100 * star->hidden_volume / volume, star->lowered_volume / 1000,
      100 * star->lowered_volume / volume, max_slope));
  return s;
}

}  // namespace sherd
