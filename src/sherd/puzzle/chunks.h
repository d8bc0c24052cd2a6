#pragma once

#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include "sherd/base/vec3.h"
#include "sherd/mesh/clip.h"
#include "sherd/mesh/mesh.h"

namespace sherd {

//! How the shell is cut into per-piece chunks before rendering.
struct ChunkOptions {
  double margin_mm = 3;  //!< how far a chunk reaches beyond its sector's walls
  double max_spread_deg =
      85;  //!< a sector reaching further than this from its mean direction gets the whole shell
  double clearance_mm = 1e-3;  //!< cut planes are moved so that no vertex lies closer to them
  int threads = 2;             //!< chunks cut at once
};

//! Half-spaces whose intersection holds the cone from O over outline (unit
//! vectors, counter-clockwise seen from outside) and everything within margin_mm
//! of it: the planes of the spherical convex hull's edges, moved out by
//! margin_mm. Empty when the outline is too wide to bound this way (the chunk
//! is then the whole shell).
std::vector<HalfSpace> chunk_region(const std::vector<Vec3>& outline, const ChunkOptions& opt = {});

//! True if p lies in every half-space (at least slack mm inside each).
bool in_region(const std::vector<HalfSpace>& region, const Vec3& p, double slack = 0);

//! mesh ∩ region, by one clip_closed per half-space; unused vertices dropped.
TriMesh cut_chunk(const TriMesh& mesh, const std::vector<HalfSpace>& region,
                  const ChunkOptions& opt = {});

//! One chunk to write: a name (the piece it serves) and the outline of its sector.
struct ChunkRequest {
  std::string name;           //!< e.g. "piece_03"; written to dir/NAME.stl
  std::vector<Vec3> outline;  //!< the sector's fragment outline
};

//! What write_chunks made of one request.
struct ChunkResult {
  std::string name;
  std::filesystem::path
      file;             //!< dir/NAME.stl, or empty if the piece should import the whole shell
  std::string failure;  //!< why the cut failed (then `file` is empty), for a note
  std::size_t triangles = 0;
  double seconds = 0;
};

//! Cuts one chunk per request from the closed shell and writes each as binary
//! STL to dir/NAME.stl (atomically), opt.threads at a time. A request whose
//! region is unbounded gets no file (result.file empty). Throws GeometryError.
//! Empty when `mesh`, as an STL stores it (single-precision corners, welded), is closed and
//! oriented; else what is wrong, in one line.
std::string stl_defects(const TriMesh& mesh);

std::vector<ChunkResult> write_chunks(const TriMesh& shell,
                                      const std::vector<ChunkRequest>& requests,
                                      const std::filesystem::path& dir,
                                      const ChunkOptions& opt = {});

}  // namespace sherd
