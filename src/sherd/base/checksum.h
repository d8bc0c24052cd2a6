#pragma once

#include <filesystem>
#include <string>
#include <string_view>

namespace sherd {

//! A file's FNV-1a 64-bit checksum as 16 hex digits ("" if it cannot be read):
//! manifest.json and print.json record it per STL, so a reprint can be checked
//! byte for byte once the original is lost.
std::string file_checksum(const std::filesystem::path& path);

//! The same checksum of a text in memory (a resolved configuration, say).
std::string text_checksum(std::string_view text);

}  // namespace sherd
