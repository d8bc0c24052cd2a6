#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "sherd/mesh/mesh.h"

namespace sherd {

//! What repair_scan may change.
struct RepairOptions {
  bool keep_all_components =
      false;  //!< false: keep only the largest part (by area); true: keep all
  //! Below this share of the area the largest part is not kept alone when every other part is
  //! closed: a figure modelled as closed parts (limbs through a body) is all of them, one solid
  //! by their winding number (ScanReport::join_parts). 0: always the largest alone.
  double min_largest_share = 0.95;
  double max_hole_size =
      0.2;  //!< the longest loop stays open (the mouth) if longer than this times the box diagonal
            //!< and close to a plane; all others are filled
  bool fill_all_holes = false;               //!< also fill larger loops (a scan with no mouth)
  std::size_t intersection_samples = 20000;  //!< triangles tested for self-intersection (0 = all)
};

//! What repair_scan found and did, for the log and the user.
struct ScanReport {
  std::size_t triangles_in = 0;
  std::size_t triangles_out = 0;
  std::size_t vertices_merged = 0;       //!< vertices at the same position welded
  std::size_t degenerate_triangles = 0;  //!< triangles using a vertex twice, dropped
  std::size_t zero_area_triangles =
      0;  //!< distinct but collinear vertices, kept (removing would open the surface)
  std::size_t duplicate_triangles = 0;   //!< same three vertices as an earlier triangle, dropped
  std::size_t non_manifold_edges = 0;    //!< edges with three or more triangles
  std::size_t non_manifold_dropped = 0;  //!< triangles dropped so that every edge has at most two
  std::size_t flipped_triangles = 0;     //!< turned to agree with their neighbours and face outward
  std::size_t orientation_conflicts =
      0;  //!< edges that no orientation could make agree (non-orientable)
  std::size_t components_found = 0;
  std::size_t components_kept = 0;
  bool join_parts = false;         //!< closed parts kept to be joined by their winding number
  std::size_t boundary_loops = 0;  //!< open loops found (after the repairs above)
  std::size_t holes_filled = 0;
  std::size_t loops_left_open = 0;  //!< large loops kept open: the mouth
  std::size_t self_intersections =
      0;  //!< intersecting pairs among the sampled triangles (reported, not fixed)
  std::size_t triangles_tested = 0;  //!< triangles tested for self-intersection
  std::vector<std::string> notes;    //!< one line per finding, for the user
};

//! Cleans a raw scan for make_shell_surfaces: welds, drops degenerate and
//! duplicate triangles and the extra triangles of non-manifold edges, orients
//! every part consistently and outward, keeps the largest part or all, fills
//! holes with fans and keeps the longest loop open if it is large (the mouth). Self-
//! intersections are counted, not fixed. Throws GeometryError when nothing
//! usable is left.
TriMesh repair_scan(const TriMesh& scan, const RepairOptions& opt, ScanReport* report = nullptr);

//! Whether an open loop looks like a scan's mouth, not a hole: close to a plane (within 0.3 of
//! its radius) and wide (a radius of at least 0.12 of `extent`, the scan's largest size).
bool mouth_like(const TriMesh& m, const std::vector<std::uint32_t>& loop, double extent);

//! Pairs of triangles sharing no vertex that intersect, among up to `samples`
//! triangles spread over the mesh (0 = all); `tested` receives the count tested.
std::size_t count_self_intersections(const TriMesh& mesh, std::size_t samples,
                                     std::size_t* tested = nullptr);

}  // namespace sherd
