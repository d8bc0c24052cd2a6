#pragma once

#include <string>
#include <utility>
#include <vector>

#include "sherd/base/vec3.h"
#include "sherd/base/xml.h"
#include "sherd/fracture/pattern.h"

namespace sherd {

//! What pattern_svg draws besides the fragments.
struct SvgOptions {
  double width = 900;              //!< image width in px; the height follows
  std::vector<std::string> notes;  //!< extra text under each piece number; may be empty
  std::vector<bool> highlight;     //!< pieces to outline boldly (e.g. base pieces); may be empty
  std::string title;               //!< caption above the map
};

//! Hammer projection of unit vector v (z up, longitude 0 at +x, seam at -x):
//! the map of the sphere is the ellipse x^2/8 + y^2/2 <= 1 (area 4 pi), y up.
std::pair<double, double> hammer_projection(const Vec3& v);

//! The colour of piece i on the map and in the viewer: golden-angle hues at high
//! lightness, soft and well separated ("#rrggbb").
std::string soft_colour(int i);

//! An equal-area map (Hammer) of the whole pattern as a standalone SVG
//! document: one filled, outlined path per fragment (class "fragment",
//! fill-rule evenodd, edges sampled along great circles, split at the seam),
//! its piece number at its site, the map outline and a title.
std::string pattern_svg(const Pattern& pattern, const SvgOptions& options = {});

}  // namespace sherd
