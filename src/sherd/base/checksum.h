#pragma once

#include <filesystem>
#include <string>
#include <string_view>

namespace sherd {

//! A file's FNV-1a 64-bit checksum as 16 hex digits ("" if it cannot be read):
//! manifest.json and print.json record it per STL, so a reprint can be checked
//! byte for byte once the original is lost.
std::string file_checksum(const std::filesystem::path& path);

//! What POSIX `cksum < FILE` prints for a file, "CRC SIZE" (CRC-32 over the bytes and the
//! length; "" if it cannot be read): the output folder's Makefile, which has no other
//! checksum tool it can count on, tells by it whether a chunk was cut from the shell there.
std::string posix_cksum(const std::filesystem::path& path);

//! The same checksum of a text in memory (a resolved configuration, say).
std::string text_checksum(std::string_view text);

}  // namespace sherd
