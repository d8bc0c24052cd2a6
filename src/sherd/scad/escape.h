#pragma once

#include <string>

namespace sherd {

//! An OpenSCAD string literal, quotes included, that reads back as `text` on
//! OpenSCAD 2021.01 and 2025: \" and \\ escaped, tab, newline and carriage
//! return as \t \n \r, other control bytes as \xNN, UTF-8 passed through.
//! Throws OutputError for text that is not valid UTF-8 or holds a NUL byte.
std::string scad_string_literal(const std::string& text);

//! A number as OpenSCAD source: 9 significant digits, no exponent surprises
//! ("1e-05" is valid OpenSCAD too), "-0" written as "0".
std::string scad_number(double value);

}  // namespace sherd
