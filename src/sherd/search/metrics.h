#pragma once

#include <array>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "sherd/base/vec3.h"
#include "sherd/fracture/pattern.h"
#include "sherd/mesh/bed_fit.h"
#include "sherd/mesh/mesh.h"
#include "sherd/mesh/raycast.h"
#include "sherd/puzzle/magnets.h"

namespace sherd {

// Quality of a fracture pattern cut from a shell: per piece, the piece is the
// shell (a closed solid) inside the fragment's cone from O.
//
// Definitions (the same in the estimate, the exact measure and on an STL):
// - A face of the piece is *outer* when its unit normal n and the unit
//   direction u of its centroid from O have cos = n.u > facing_cosine (it faces
//   away from O: what the player sees), *inner* when cos < -facing_cosine, and
//   a side face otherwise (fracture walls through O have cos = 0).
// - The piece's *centre* c is the outer-area-weighted mean of its outer faces'
//   centroids, normalised.
// - *Size across* is the minimal caliper width (the least width over all
//   directions) of the convex hull of the piece's points projected on the plane
//   through O perpendicular to c: the narrowest slot the piece would pass
//   through flat-on. The paper asks for 50.8 mm (2 in) for ages 6 to 8.
// - *Inscribed radius*: the largest distance, in mm on the piece's mean outer
//   radius, from a point of the fragment to its outline; *roundness* =
//   2 inscribed radius / size across (1 for a disc, small for a sliver).
// - *Length*: the largest caliper width (diameter) of the same projected hull.
// - *Elongation*: the fragment's diameter on the unit sphere (the largest arc
//   between two of its points) over the diameter of a round cap of the same
//   area: 1 for a cap, 1.25 for a small square, 1.6 for a 1 x 3 strip, 2.0 for
//   1 x 5. A ragged (non-convex) piece more than max_elongation (2) times as
//   long as a round cap of its area is a sliver (a convex one is judged by its
//   size across alone, as before). Measured on the sphere, as the sector's shape: the
//   projection of a piece that wraps round the artefact would shorten it.
// - *Width*: across in its narrowest direction. For a convex fragment (every
//   Voronoi cell) it is the size across; a ragged, non-convex one (the
//   hierarchical fracture's) can be a curved strip whose hull spans its hollow,
//   so its width is also at most the widest disc it holds, 2 inscribed radii.
// - *Spike fraction*: the share of the piece's outer area farther than
//   spike_width / 2 from every disc of diameter spike_width that fits in the
//   fragment (a morphological opening on the search grid): the area in parts
//   narrower than spike_width, i.e. spikes, necks and slivers.
// - *Components*: parts of the piece connected through material: in the
//   estimate on the search grid (radial intervals of neighbouring grid rays that
//   overlap), in the exact measure those of the shell cut by the piece's walls;
//   parts with less than min_component_share of the piece's volume are crumbs,
//   counted separately. With adopt_loose only the largest part counts: the
//   shell is one solid, so every other part touches a neighbouring piece across
//   a wall, and render hands it to that neighbour (pattern.adopt); the exact
//   measure also counts the parts find_handovers could not hand over.
// - *Area balance*: the coefficient of variation (standard deviation / mean)
//   of the outer areas of the non-empty pieces.

//! Thresholds, the search grid and the score's weights.
struct MetricOptions {
  double min_size_across = 50.8;      //!< hard: every piece at least this across and wide, mm
  double max_elongation = 2;          //!< hard: no fragment longer than this times a round cap
  bool require_one_component = true;  //!< hard: no piece in two or more parts
  //! Parts of a piece other than its largest are not counted: render hands them to
  //! the neighbours they touch (pattern.adopt).
  bool adopt_loose = false;
  bool require_magnets = true;   //!< hard: k_min magnets fit in every piece
  bool require_pull_off = true;  //!< hard (exact check, with a core): every piece comes off it
  bool allow_empty = false;      //!< a sector with no material is not a rejection
  MagnetOptions magnets;         //!< k_min, sizes and margins of the fit test
  double kerf = 0;               //!< mm, as sector.kerf
  //! hard (exact check): every piece fits this print bed as `sherd print` lays it (bed_fit.h);
  //! none: not checked.
  std::optional<Bed> bed;
  double bed_margin = 5;              //!< print.margin
  double facing_cosine = 0.02;        //!< outer / inner / side face split (see above)
  double spike_width = 15;            //!< mm: parts narrower than this are spikes
  double min_component_share = 0.02;  //!< smaller parts are crumbs, not components
  double min_chip_volume =
      50;         //!< mm³: smaller crumbs are specks that render drops (verify's kSpeckVolume)
  int grid = 64;  //!< search grid: cube-map cells per face edge (6 grid² rays)
  double locator_edge_deg =
      8;  //!< fragments are cut into spherical triangles this small for point location
  //! Score weights (score in [0, 1], higher is better): margin of the smallest
  //! size across over the minimum (full at +100 %), area balance (1 - cv),
  //! roundness of the least round piece, and 1 - the largest spike fraction.
  double w_size = 0.3, w_balance = 0.3, w_round = 0.2, w_spike = 0.2;
};

//! One piece's figures; areas in mm², lengths in mm.
struct PieceMetrics {
  bool empty = false;  //!< the sector holds no shell material
  double outer_area = 0, inner_area = 0;
  Vec3 centre;  //!< unit
  double size_across = 0;
  int components = 0, crumbs = 0;
  int magnets_fit = 0;  //!< magnets the fit test found room for (up to k_min)
  double magnet_margin =
      0;  //!< best room left beyond edge_margin for a hole, mm (negative: none fits)
  std::string magnet_problem;  //!< why no hole fits at all (the placement's first problem)
  double inscribed_radius = 0, roundness = 0, spike_fraction = 0;
  double length = 0;              //!< largest caliper width of the projected hull, mm
  bool convex = true;             //!< the fragment's outline is convex (a Voronoi cell)
  double width = 0;               //!< across in its narrowest direction, mm (see above)
  double elongation = 0;          //!< fragment diameter / the diameter of a cap of its area
  double pull_off_share = 0;      //!< exact check only: pull_off_share of its shell surface points
  std::optional<BedFit> bed_fit;  //!< exact check with a bed only: how it lies best on it
};

//! A whole candidate: its pieces, the puzzle figures, the verdict and the score.
struct PuzzleMetrics {
  std::vector<PieceMetrics> pieces;
  double area_cv = 0, min_size_across = 0, min_roundness = 0, max_spike_fraction = 0;
  double min_width = 0, max_elongation = 0;  //!< the slivers' gates: narrowest width, longest
  double outer_area = 0;                     //!< sum over pieces, mm²
  bool pass = false;
  //! The exact check stopped at a piece in parts (exact_parts): pull-off and magnets not measured.
  bool parts_only = false;
  //! The exact check stopped at a piece too large for MetricOptions::bed: nothing else measured.
  bool too_large = false;
  std::vector<std::string>
      reasons;  //!< why rejected, one line each ("piece_03: 41.2 mm across, need 50.8")
  double score = 0;
};

//! The shell sampled once on a cube-map grid of rays from O: per cell, the
//! radial intervals inside the material and the outer / inner face area of
//! the triangles whose centroid direction falls in the cell.
struct ShellGrid {
  int n = 0;                                   //!< cells per face edge
  double cell_angle = 0;                       //!< radians, mean cell size
  std::vector<Vec3> dir;                       //!< cell centre directions
  std::vector<std::array<int, 4>> neighbours;  //!< four edge neighbours (across cube faces too)
  std::vector<int> first;                      //!< intervals of cell i: [first[i], first[i + 1])
  std::vector<std::pair<double, double>> intervals;  //!< (t_in, t_out), mm from O
  std::vector<double> outer_area, inner_area;        //!< per cell, mm²
  std::vector<Vec3> outer_moment;                    //!< per cell: sum of outer area times centroid
  //! Cell whose cube-map square contains direction d (any length).
  int cell_of(const Vec3& d) const;
};

//! Casts the grid's rays and bins the triangles; about 25 k rays for n = 64.
ShellGrid make_shell_grid(const TriMesh& shell, const Bvh& bvh, int n, double facing_cosine = 0.02,
                          int threads = 1);

//! Point location on a pattern: every fragment cut into small convex
//! spherical triangles, bucketed on a coarse cube map.
class PatternLocator {
 public:
  //! `inflate` (radians) widens every bucket, so a query cap of that radius
  //! finds every triangle it touches (used by the exact clipper).
  PatternLocator(const Pattern& pattern, double max_edge_deg, double inflate = 0);
  //! Fragment containing unit vector d (nearest triangle when d lies in a crack).
  int locate(const Vec3& d) const;
  //! The same, trying triangle *hint first and leaving the containing triangle there (-1: none).
  int locate(const Vec3& d, int* hint) const;
  //! A spherical triangle: its corners, edge normals (inside: all dots >= 0) and fragment.
  struct Tri {
    Vec3 v[3], n[3], centre;
    double cos_radius = 1;
    int fragment = 0;
  };
  //! Triangles possibly touching a cap of radius `inflate` around d.
  const std::vector<int>& near(const Vec3& d) const;
  //! The triangles whose bounding caps touch the cap of cosine `cos_radius` around unit d,
  //! however wide (wider than `inflate`), ascending, into *out.
  void near(const Vec3& d, double cos_radius, std::vector<int>* out) const;
  const std::vector<Tri>& triangles() const { return tris_; }

 private:
  int bucket_of(const Vec3& d) const;
  int m_ = 32;
  std::vector<Tri> tris_;
  std::vector<std::vector<int>> buckets_;
  //! Per bucket: its own bounding cap (centre, cosine of its radius, without `inflate`) and
  //! its four neighbours on the cube map.
  std::vector<Vec3> bucket_centre_;
  std::vector<double> bucket_cos_;
  std::vector<std::array<int, 4>> adjacent_;
};

//! A piece comes off the core by a straight pull in some direction within
//! `max_angle_deg` of the direction of its points' centroid from O: the least
//! share, over 73 such directions and a walk from the best of them in steps
//! down to 0.2 degrees, of (up to 1500 of) `points` whose ray in that
//! direction passes through `core` for kPullOffChord or more. The walk stops
//! once a direction leaves fewer than `enough` of them held. 0 for a piece that slides off; large
//! for one that wraps around a part of the core (a ring around a core limb).
double pull_off_share(const std::vector<Vec3>& points, const Bvh& core, double max_angle_deg = 60,
                      double enough = 0.01);

//! Largest pull_off_share of a piece that can be assembled: rays from points
//! on its inner face graze the core across the clearance.
inline constexpr double kPullOffTolerance = 0.01;

//! The search's stricter bound: its points are the shell's inside the sector,
//! verify's the rendered piece's, so a pattern near the bound may pass one and
//! not the other; half the tolerance keeps what the search picks passing verify.
inline constexpr double kPullOffSearchTolerance = kPullOffTolerance / 2;

//! Shortest stretch (mm) of a pull ray inside the core that holds a piece: the
//! core's clearance. Shorter ones touch a crease of the core and slide past;
//! the rays of pieces that wrap a core part run 4 to 25 mm through it.
inline constexpr double kPullOffChord = 0.5;

//! Fast estimate for `pattern` = base rotated by `rotation` (base is what
//! `locator` was built on), everything from the grid: areas to about a cell
//! along the outlines, size across from the outline sampled on the grid.
PuzzleMetrics estimate_metrics(const Pattern& base, const PatternLocator& locator,
                               const Mat3& rotation, const ShellGrid& grid,
                               const MetricOptions& opt);

//! The grid figures of a pattern whose fragment of grid cell c is labels[c]
//! (pattern = base rotated by rotation): areas and centres, size across from
//! the outlines sampled on the grid, components, inscribed radius, spikes and
//! the fast magnet fit (thickness and edge distance on grid rays); not judged.
PuzzleMetrics grid_metrics(const Pattern& base, const std::vector<int>& labels,
                           const Mat3& rotation, const ShellGrid& grid, const MetricOptions& opt);

//! Exact figures for one pattern: areas, centres and size across from the
//! shell's triangles clipped to every fragment's cone; components from the shell cut
//! by each convex fragment's walls (exact_parts), else from the grid; roundness
//! and spikes from the grid; magnets by place_magnets (core may be null) on `threads` threads.
PuzzleMetrics measure_metrics(const Pattern& pattern, const TriMesh& shell, const Bvh& bvh,
                              const ShellGrid& grid, const MetricOptions& opt,
                              const Bvh* core = nullptr, int threads = 1);

//! The shell inside a convex outline's cone (cut by the planes of its walls): the piece as
//! render cuts it (kerf 0, no magnet holes); nothing for a non-convex outline or a shell the
//! walls cannot cut (not closed).
std::optional<TriMesh> exact_cut(const TriMesh& shell, const std::vector<Vec3>& outline);

//! The parts of the shell inside a convex outline's cone (the piece as render cuts it, kerf
//! 0), as (components, crumbs) by the definitions above (with adopt_loose: 1 and 0 for any
//! material); nothing for a non-convex outline or a shell the walls cannot cut (not closed).
std::optional<std::pair<int, int>> exact_parts(const TriMesh& shell,
                                               const std::vector<Vec3>& outline,
                                               const MetricOptions& opt);

//! Area, centre, size across, length, width, elongation and components
//! (split_components) of a rendered piece (kerf 0), by the definitions above,
//! to compare with measure_metrics; the inscribed radius (of a ragged piece
//! only) from the STL's vertices' distance to the fragment's walls.
PieceMetrics measure_piece_stl(const TriMesh& piece, const Fragment& fragment,
                               const MetricOptions& opt = {});

//! Hard constraints (reasons) and the score from the pieces' figures.
void judge(PuzzleMetrics& metrics, const MetricOptions& opt);

//! Minimal caliper width of the convex hull of 2D points (x, y).
double min_width(std::vector<std::pair<double, double>> points);

//! The least and the largest caliper width of the convex hull of 2D points.
struct HullExtent {
  double width = 0, length = 0;
};
HullExtent hull_extent(std::vector<std::pair<double, double>> points);

//! Whether a counter-clockwise spherical outline turns left at every corner.
bool is_convex_outline(const std::vector<Vec3>& outline);

//! Width of a piece from its size across, inscribed radius and convexity (the
//! definitions above).
void finish_shape(PieceMetrics& piece);

//! Elongation of a fragment outline on the unit sphere (the definition above).
double fragment_elongation(const std::vector<Vec3>& outline);

//! Euler angles in degrees (x, then y, then z) with rotation_from_euler_degrees(angles) == q.
Vec3 euler_degrees(const Mat3& q);

nlohmann::json to_json(const PieceMetrics& m);
nlohmann::json to_json(const PuzzleMetrics& m);

}  // namespace sherd
