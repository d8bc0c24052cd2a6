#include "sherd/fracture/pattern_io.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "sherd/base/errors.h"
#include "sherd/fracture/sphere.h"
#include "sherd/fracture/voronoi.h"
#include "temp_dir.h"

namespace sherd {
namespace {

namespace fs = std::filesystem;

fs::path scratch_dir() { return test::fresh_dir("pattern-io"); }

Pattern sample_pattern() {
  VoronoiOptions opt;
  opt.cells = 16;
  opt.rotation = "random";
  return voronoi_pattern(opt, 2024);
}

void expect_same(const Pattern& a, const Pattern& b) {
  EXPECT_EQ(a.kind, b.kind);
  EXPECT_EQ(a.seed, b.seed);
  for (int i = 0; i < 3; ++i)
    for (int k = 0; k < 3; ++k) EXPECT_EQ(a.rotation.m[i][k], b.rotation.m[i][k]);
  EXPECT_EQ(a.parameters, b.parameters);
  ASSERT_EQ(a.fragments.size(), b.fragments.size());
  for (std::size_t i = 0; i < a.fragments.size(); ++i) {
    EXPECT_EQ(a.fragments[i].outline, b.fragments[i].outline);  // bit for bit
    EXPECT_EQ(a.fragments[i].site, b.fragments[i].site);
    EXPECT_EQ(a.fragments[i].neighbours, b.fragments[i].neighbours);
  }
}

// The message of the InputError thrown by f, or "" if none.
template <typename F>
std::string input_error(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(PatternIo, JsonRoundTripIsExact) {
  const Pattern p = sample_pattern();
  expect_same(p, pattern_from_json(nlohmann::json::parse(pattern_to_json(p).dump()), "mem"));
}

TEST(PatternIo, FileRoundTripIsExactAndLeavesNoTempFile) {
  const fs::path dir = scratch_dir();
  const fs::path file = dir / "pattern.json";
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    VoronoiOptions opt;
    opt.cells = static_cast<int>(2 + seed * 40);
    opt.rotation_degrees = {10, 20, 30};
    const Pattern p = voronoi_pattern(opt, seed);
    write_pattern_json(p, file);
    expect_same(p, read_pattern_json(file));
  }
  EXPECT_FALSE(fs::exists(dir / "pattern.json.tmp"));
}

TEST(PatternIo, JsonLayoutHasPieceNamesAndAreas) {
  const Pattern p = sample_pattern();
  const nlohmann::json j = pattern_to_json(p);
  EXPECT_EQ(j.at("kind"), "voronoi");
  EXPECT_EQ(j.at("rotation").size(), 3u);
  ASSERT_EQ(j.at("fragments").size(), 16u);
  EXPECT_EQ(j.at("fragments")[0].at("piece"), "piece_01");
  EXPECT_EQ(j.at("fragments")[15].at("piece"), "piece_16");
  double total = 0;
  for (const auto& f : j.at("fragments")) total += f.at("area").get<double>();
  EXPECT_NEAR(total, 4 * 3.141592653589793, 1e-9);
}

TEST(PatternIo, BadFieldsNameTheSourceAndField) {
  const nlohmann::json good = pattern_to_json(sample_pattern());
  auto broken = [&](auto edit) {
    nlohmann::json j = good;
    edit(j);
    return input_error([&] { pattern_from_json(j, "my/pattern.json"); });
  };
  std::string m = broken([](auto& j) { j.erase("kind"); });
  EXPECT_NE(m.find("my/pattern.json: kind is missing"), std::string::npos) << m;
  m = broken([](auto& j) { j["seed"] = -4; });
  EXPECT_NE(m.find("seed"), std::string::npos) << m;
  m = broken([](auto& j) { j["rotation"][1] = {1, 2}; });
  EXPECT_NE(m.find("rotation[1]"), std::string::npos) << m;
  m = broken([](auto& j) { j["fragments"][3]["outline"][2] = {0.5, 0, 0}; });
  EXPECT_NE(m.find("fragments[3].outline[2] must be a unit vector"), std::string::npos) << m;
  m = broken([](auto& j) { j["fragments"][3]["outline"][1] = "north"; });
  EXPECT_NE(m.find("fragments[3].outline[1] must be an array"), std::string::npos) << m;
  m = broken([](auto& j) { j["fragments"][5]["neighbours"].push_back(16); });
  EXPECT_NE(m.find("fragments[5].neighbours["), std::string::npos) << m;
  m = broken([](auto& j) { j["fragments"][0].erase("site"); });
  EXPECT_NE(m.find("fragments[0].site is missing"), std::string::npos) << m;
  m = broken([](auto& j) { j["fragments"] = nlohmann::json::array(); });
  EXPECT_NE(m.find("fragments must be"), std::string::npos) << m;
  m = broken([](auto& j) { j = nlohmann::json::array(); });
  EXPECT_NE(m.find("must be a JSON object"), std::string::npos) << m;
}

TEST(PatternIo, MissingOrCorruptFileIsAnInputError) {
  const fs::path dir = scratch_dir();
  const std::string missing = input_error([&] { read_pattern_json(dir / "nope.json"); });
  EXPECT_NE(missing.find("nope.json: cannot open"), std::string::npos) << missing;
  { std::ofstream(dir / "bad.json") << "{\"kind\": \"voronoi\", "; }
  const std::string corrupt = input_error([&] { read_pattern_json(dir / "bad.json"); });
  EXPECT_NE(corrupt.find("bad.json: not valid JSON"), std::string::npos) << corrupt;
  EXPECT_EQ(corrupt.find('\n'), std::string::npos);
}

TEST(PatternIo, UnwritableDirectoryIsAnOutputError) {
  EXPECT_THROW(write_pattern_json(sample_pattern(), "/nonexistent-dir/pattern.json"), OutputError);
}

}  // namespace
}  // namespace sherd
