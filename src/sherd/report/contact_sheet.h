#pragma once

#include <string>

#include "sherd/search/search.h"

namespace sherd {

//! What the contact sheet shows.
struct ContactSheetOptions {
  int top = 8;       //!< best candidates shown
  int rejected = 4;  //!< best-scoring rejected candidates shown after them
  int columns = 4;
  double tile_width = 320;  //!< px per pattern map
  std::string title;        //!< caption of the sheet
};

//! An SVG sheet like the paper's Fig. 10: the top candidates and a few
//! rejected ones as equal-area pattern maps (pattern_svg), each captioned with
//! its rank, seed, rotation and score, and for a rejected one the reasons; the
//! pieces named in a reason are outlined boldly, the chosen candidate is framed.
//! Patterns are made again by `factory`.
std::string contact_sheet(const SearchResult& result, const PatternFactory& factory,
                          const ContactSheetOptions& options = {});

}  // namespace sherd
