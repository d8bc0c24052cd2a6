#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "sherd/base/vec3.h"
#include "sherd/mesh/mesh.h"
#include "sherd/puzzle/magnets.h"
#include "sherd/puzzle/sector.h"

namespace sherd {

//! A loose part of a sector's material handed to a neighbour (Handover): the
//! box (a sector from box.r_near to box.r_far over a small outline).
struct GivenPart {
  std::string to;                     //!< receiving piece, e.g. "piece_07"
  double volume = 0;                  //!< mm³, for the comment
  std::vector<SectorGeometry> boxes;  //!< outline first, then Steiner points; their union
  std::string region;  //!< instead of boxes: an STL holding the part, as written into the .scad
};

//! A loose part a piece receives: the donor sector's material inside the box.
struct TakenPart {
  std::string from;                   //!< donor piece, e.g. "piece_04"
  double volume = 0;                  //!< mm³, for the comment
  SectorGeometry donor;               //!< the donor's sector (as in its piece_NN.scad)
  std::vector<SectorGeometry> boxes;  //!< as the donor's GivenPart
  std::string region;                 //!< as the donor's GivenPart
};

//! Everything that goes into one scad/piece_NN.scad.
struct PieceScad {
  std::string name;           //!< file stem, e.g. "piece_01"
  int index = 0;              //!< 0-based fragment index in the pattern
  int count = 0;              //!< number of fragments in the pattern
  std::string pattern_kind;   //!< "voronoi" or "hierarchical"
  std::uint64_t seed = 0;     //!< the pattern's seed
  std::vector<Vec3> outline;  //!< the fragment outline, as in the pattern
  SectorGeometry sector;      //!< its cap triangulation (outline first)
  double kerf = 0;            //!< recorded in the header; the call uses params.scad's kerf
  std::string shell_path;     //!< recorded in the header; the call uses params.scad's shell_file
  std::string comment;        //!< more header lines (parameters that made it), may be empty
  std::vector<HoleCylinder> holes;     //!< magnet holes (piece_hole()); empty = none
  std::vector<PaperHole> paper_holes;  //!< the paper's construction instead of holes; empty = none
  std::vector<TriMesh>
      engraving;        //!< the engraved number's solids (Engraving::solids); empty = none
  int hole_sides = 32;  //!< MagnetOptions::sides
  //! params.scad's magnet_hole_r: holes of this radius name it; none = numbers.
  std::optional<double> magnet_hole_radius;
  //! If not empty: the piece imports this closed part of the shell near its
  //! sector (relative to scad/, e.g. "../mesh/chunks/piece_01.stl") instead of
  //! params.scad's shell_file; the result is the same, the import smaller.
  std::string chunk_path;
  double chunk_margin =
      0;  //!< how far (mm) the chunk reaches beyond the sector's walls, for the comment
  std::vector<GivenPart> given;  //!< loose parts cut off and given to neighbours
  std::vector<TakenPart> taken;  //!< neighbours' loose parts added to this piece
};

//! The global parameters in scad/params.scad, shared by every piece.
struct ParamsScad {
  std::string
      shell_path;       //!< as written into the .scad, relative to scad/, e.g. "../mesh/shell.stl"
  double r_near = 0;    //!< near radius of every sector, mm
  double r_far = 0;     //!< far radius of every sector, mm (the largest any piece needs)
  double kerf = 0;      //!< gap between neighbouring pieces, mm
  std::string comment;  //!< header lines, may be empty
  std::optional<double> magnet_hole_radius;  //!< written as magnet_hole_r; none = no magnets
  //! More named numbers, written as `name = value;`.
  std::vector<std::pair<std::string, double>> extra;
};

//! Text of scad/piece_NN.scad: a header saying what made it, `use <puzzle.scad>`,
//! `include <params.scad>`, the named outline and cap points, and the piece() call.
std::string piece_scad(const PieceScad& piece);

//! Text of scad/params.scad.
std::string params_scad(const ParamsScad& params);

//! Text of scad/puzzle.scad (scad-templates/puzzle.scad, embedded at build time).
std::string puzzle_library_scad();

//! Writes text to path through a temporary file in the same folder and a
//! rename, so a reader never sees half a file. Throws OutputError.
void write_text_atomic(const std::filesystem::path& path, const std::string& text);

}  // namespace sherd
