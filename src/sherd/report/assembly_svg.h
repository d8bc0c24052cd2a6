#pragma once

#include <string>
#include <vector>

#include "sherd/base/vec3.h"
#include "sherd/fracture/pattern.h"

namespace sherd {

//! One row of the assembly sheet, by fragment index.
struct AssemblyPiece {
  bool base = false;          //!< a fixed base piece (glued or fused), no magnets
  bool printed = true;        //!< false when the sector holds no material (no piece)
  std::vector<Vec3> magnets;  //!< hole directions from O (unit vectors)
  std::string note;           //!< free text for the table (e.g. a magnet problem); may be empty
};

//! What the sheet shows besides the pattern.
struct AssemblySheet {
  std::string title;                  //!< e.g. the puzzle name
  std::vector<AssemblyPiece> pieces;  //!< one per fragment, in pattern order
  bool base_fused = false;            //!< base pieces are part of the core print
  double map_width = 900;             //!< px
  //! Pictures beside the sheet, relative to it (rendered from viewer.html's scene); empty = none.
  std::string exploded_picture;         //!< the puzzle exploded, seen from the front
  std::vector<std::string> thumbnails;  //!< one per piece, in pattern order; "" = none
};

//! The polarity rule printed on the sheet: every piece magnet one way, every
//! core magnet the other, so any piece fits any core position without repelling.
std::string polarity_rule();

//! A standalone HTML page: the pattern map (Hammer, piece numbers, base pieces
//! outlined in red, magnet positions as dots), the polarity rule, and a table
//! of pieces (base or magnet count, the STL to reprint).
std::string assembly_html(const Pattern& pattern, const AssemblySheet& sheet);

}  // namespace sherd
