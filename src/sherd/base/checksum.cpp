#include "sherd/base/checksum.h"

#include <fmt/format.h>

#include <cstdint>
#include <fstream>
#include <vector>

namespace sherd {

namespace fs = std::filesystem;

std::string file_checksum(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return "";
  std::uint64_t h = 1469598103934665603ull;
  std::vector<char> buf(1 << 16);
  while (in) {
    in.read(buf.data(), static_cast<std::streamsize>(buf.size()));
    for (std::streamsize i = 0; i < in.gcount(); ++i) {
      h ^= static_cast<unsigned char>(buf[static_cast<std::size_t>(i)]);
      h *= 1099511628211ull;
    }
  }
  return fmt::format("{:016x}", h);
}

std::string text_checksum(std::string_view text) {
  std::uint64_t h = 1469598103934665603ull;
  for (char ch : text) {
    h ^= static_cast<unsigned char>(ch);
    h *= 1099511628211ull;
  }
  return fmt::format("{:016x}", h);
}

}  // namespace sherd
