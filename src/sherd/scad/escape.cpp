#include "sherd/scad/escape.h"

#include <fmt/format.h>

#include <cmath>

#include "sherd/base/errors.h"

namespace sherd {
namespace {

//! Length of the UTF-8 sequence starting at s[i], or 0 if it is not valid UTF-8.
std::size_t utf8_length(const std::string& s, std::size_t i) {
  const auto c = static_cast<unsigned char>(s[i]);
  std::size_t len = c < 0x80           ? 1
                    : (c >> 5) == 0x6  ? 2
                    : (c >> 4) == 0xe  ? 3
                    : (c >> 3) == 0x1e ? 4
                                       : 0;
  if (len == 0 || i + len > s.size()) return 0;
  std::uint32_t cp = len == 1 ? c : len == 2 ? (c & 0x1fu) : len == 3 ? (c & 0x0fu) : (c & 0x07u);
  for (std::size_t k = 1; k < len; ++k) {
    const auto d = static_cast<unsigned char>(s[i + k]);
    if ((d >> 6) != 0x2) return 0;
    cp = (cp << 6) | (d & 0x3fu);
  }
  // Reject overlong forms, surrogates and code points past U+10FFFF.
  static constexpr std::uint32_t min_cp[5] = {0, 0, 0x80, 0x800, 0x10000};
  if (cp < min_cp[len] || (cp >= 0xd800 && cp <= 0xdfff) || cp > 0x10ffff) return 0;
  return len;
}

}  // namespace

std::string scad_string_literal(const std::string& text) {
  std::string out = "\"";
  for (std::size_t i = 0; i < text.size();) {
    const char c = text[i];
    const std::size_t len = utf8_length(text, i);
    if (len == 0)
      throw OutputError(fmt::format(
          "path \"{}\" is not valid UTF-8, which OpenSCAD cannot read; rename the file", text));
    if (len > 1) {
      out.append(text, i, len);  // OpenSCAD reads its source as UTF-8
      i += len;
      continue;
    }
    switch (c) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\t':
        out += "\\t";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\r':
        out += "\\r";
        break;
      case '\0':
        throw OutputError("a path written into a .scad file holds a NUL byte");
      default:
        if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f)
          out += fmt::format("\\x{:02x}", static_cast<unsigned>(static_cast<unsigned char>(c)));
        else
          out += c;
    }
    ++i;
  }
  out += '"';
  return out;
}

std::string scad_number(double value, int digits) {
  if (!std::isfinite(value))
    throw OutputError(fmt::format("cannot write the number {} into a .scad file", value));
  if (std::abs(value) < 1e-12) return "0";
  return fmt::format("{:.{}g}", value, digits);
}

}  // namespace sherd
