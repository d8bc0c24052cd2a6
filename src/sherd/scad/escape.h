#pragma once

#include <string>

namespace sherd {

//! An OpenSCAD string literal, quotes included, that reads back as `text` on
//! OpenSCAD 2021.01 and 2025: \" and \\ escaped, tab, newline and carriage
//! return as \t \n \r, other control bytes as \xNN, UTF-8 passed through.
//! Throws OutputError for text that is not valid UTF-8 or holds a NUL byte.
std::string scad_string_literal(const std::string& text);

//! A number as OpenSCAD source, the one formatter of every number sherd writes:
//! `digits` significant digits (9 read well; hole axes and engraved solids keep
//! 11, a cap that would flip when rounded keeps 17), no exponent surprises
//! ("1e-05" is valid OpenSCAD too), "0" for 0, -0 and anything below 1e-12 in
//! size. Throws OutputError for NaN and infinity.
std::string scad_number(double value, int digits = 9);

}  // namespace sherd
