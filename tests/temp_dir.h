#pragma once

// A fresh folder for one test, made by mkdtemp under $TMPDIR (else /tmp): two checkouts,
// two ctest runs or two tests at once never share one. Removed when the test passed; kept,
// and named on stderr, when it failed, to look at what the test wrote.
#include <gtest/gtest.h>
#include <stdlib.h>  // mkdtemp

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace sherd::test {

class TempDir {
 public:
  //! `tag` goes into the folder's name (sherd-TAG-XXXXXX), to tell whose it is.
  explicit TempDir(const std::string& tag = "test") {
    const char* env = std::getenv("TMPDIR");
    const std::filesystem::path base = env && *env ? env : "/tmp";
    std::string pattern = (base / ("sherd-" + tag + "-XXXXXX")).string();
    if (!::mkdtemp(pattern.data()))
      throw std::runtime_error("cannot make a temporary folder " + pattern);
    path_ = pattern;
  }
  ~TempDir() {
    if (::testing::Test::HasFailure() ||
        ::testing::UnitTest::GetInstance()->failed_test_count() > 0) {
      std::fprintf(stderr, "kept the failed test's folder %s\n", path_.c_str());
      return;
    }
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::filesystem::path& p) const { return path_ / p; }

 private:
  std::filesystem::path path_;
};

//! A fresh folder (a TempDir) that lives until the test program ends, for helpers that
//! return a path.
inline std::filesystem::path fresh_dir(const std::string& tag) {
  static std::vector<std::unique_ptr<TempDir>> dirs;
  return dirs.emplace_back(std::make_unique<TempDir>(tag))->path();
}

}  // namespace sherd::test
