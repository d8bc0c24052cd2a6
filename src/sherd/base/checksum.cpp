#include "sherd/base/checksum.h"

#include <fmt/format.h>

#include <array>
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

namespace {

std::uint32_t cksum_step(std::uint32_t crc, unsigned char byte) {
  crc ^= std::uint32_t{byte} << 24;
  for (int k = 0; k < 8; ++k) crc = (crc & 0x80000000u) ? (crc << 1) ^ 0x04C11DB7u : crc << 1;
  return crc;
}

}  // namespace

std::string posix_cksum(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return "";
  static const auto table = [] {
    std::array<std::uint32_t, 256> t{};
    for (unsigned b = 0; b < 256; ++b) t[b] = cksum_step(0, static_cast<unsigned char>(b));
    return t;
  }();
  std::uint32_t crc = 0;
  std::uint64_t size = 0;
  std::vector<char> buf(1 << 16);
  while (in) {
    in.read(buf.data(), static_cast<std::streamsize>(buf.size()));
    for (std::streamsize i = 0; i < in.gcount(); ++i)
      crc = (crc << 8) ^
            table[(crc >> 24) ^ static_cast<unsigned char>(buf[static_cast<std::size_t>(i)])];
    size += static_cast<std::uint64_t>(in.gcount());
  }
  for (std::uint64_t n = size; n > 0; n >>= 8)
    crc = cksum_step(crc, static_cast<unsigned char>(n & 0xff));
  return fmt::format("{} {}", ~crc, size);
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
