#include "sherd/base/checksum.h"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "sherd/base/rng.h"
#include "temp_dir.h"

namespace sherd {
namespace {

namespace fs = std::filesystem;

// What the system's `cksum < FILE` prints, without its newline ("" when it cannot run).
std::string system_cksum(const fs::path& file) {
  std::FILE* p = ::popen(fmt::format("cksum < '{}' 2>/dev/null", file.string()).c_str(), "r");
  if (!p) return "";
  std::string out;
  char buf[256];
  while (std::fgets(buf, sizeof buf, p)) out += buf;
  if (::pclose(p) != 0) return "";
  while (!out.empty() && (out.back() == '\n' || out.back() == ' ')) out.pop_back();
  return out;
}

// The output folder's Makefile compares a chunk's record with what `cksum` prints there:
// sherd must print the same for files of every length (the length goes into the CRC in as
// many bytes as it needs).
TEST(PosixCksum, MatchesTheCksumProgram) {
  const test::TempDir tmp("cksum");
  const fs::path dir = tmp.path();
  Rng rng(7);
  for (std::size_t size : {0, 1, 255, 256, 70000, 200003}) {
    const fs::path file = dir / fmt::format("f{}", size);
    {
      std::ofstream out(file, std::ios::binary);
      for (std::size_t i = 0; i < size; ++i) out.put(static_cast<char>(rng.uniform() * 256));
    }
    const std::string expected = system_cksum(file);
    if (expected.empty()) GTEST_SKIP() << "no cksum program here";
    EXPECT_EQ(posix_cksum(file), expected) << size << " bytes";
  }
  EXPECT_EQ(posix_cksum(dir / "missing"), "");
}

}  // namespace
}  // namespace sherd
