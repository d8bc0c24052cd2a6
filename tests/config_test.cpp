#include "sherd/pipeline/config.h"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <fstream>
#include <regex>
#include <sstream>

#include "sherd/base/errors.h"
#include "sherd/pipeline/commands.h"
#include "temp_dir.h"

namespace sherd {
namespace {

using nlohmann::json;

std::string error_of(const json& user,
                     std::vector<std::pair<std::string, std::string>> overrides = {}) {
  try {
    resolve_config(user, "/tmp", "puzzle.json", overrides);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(Config, DefaultsFillEveryKey) {
  Config c = resolve_config(json{{"input", "urn.stl"}}, "/data", "puzzle.json");
  EXPECT_EQ(c.at("pattern.pieces"), 16);
  EXPECT_EQ(c.at("mesh.height"), "auto");
  EXPECT_EQ(c.at("mesh.max_height"), 600.0);
  EXPECT_EQ(c.name(), "urn");
  EXPECT_EQ(c.input(), std::filesystem::path("/data/urn.stl"));
  EXPECT_EQ(c.at("output"), "out/urn");
  for (const auto& k : config_keys()) EXPECT_NO_THROW(c.at(k.key)) << k.key;
}

TEST(Config, EveryKeyIsDocumented) {
  for (const auto& k : config_keys()) EXPECT_FALSE(k.doc.empty()) << k.key;
}

TEST(Config, FileValuesThenOverridesWin) {
  json user = {{"input", "a.stl"}, {"pattern", {{"pieces", 8}, {"seed", 5}}}};
  Config c = resolve_config(user, "/tmp", "p.json",
                            {{"pattern.pieces", "12"}, {"pattern.kind", "hierarchical"}});
  EXPECT_EQ(c.at("pattern.pieces"), 12);
  EXPECT_EQ(c.at("pattern.seed"), 5);
  EXPECT_EQ(c.at("pattern.kind"), "hierarchical");
}

TEST(Config, UnknownKeyNamesItAndSuggestsTheNearest) {
  std::string e = error_of(json{{"input", "a.stl"}, {"pattern", {{"piece", 8}}}});
  EXPECT_NE(e.find("pattern.piece"), std::string::npos) << e;
  EXPECT_NE(e.find("did you mean \"pattern.pieces\""), std::string::npos) << e;
  e = error_of(json{{"input", "a.stl"}, {"hieght", 3}});
  EXPECT_NE(e.find("mesh.height"), std::string::npos) << e;
}

TEST(Config, UnknownOverrideIsAnError) {
  std::string e = error_of(json{{"input", "a.stl"}}, {{"render.job", "2"}});
  EXPECT_NE(e.find("render.jobs"), std::string::npos) << e;
}

TEST(Config, OutOfRangeValuesNameTheFieldAndTheFix) {
  EXPECT_NE(error_of(json{{"input", "a.stl"}, {"pattern", {{"pieces", 1}}}})
                .find("pattern.pieces = 1 is out of range: use 2 to 1000"),
            std::string::npos);
  EXPECT_NE(
      error_of(json{{"input", "a.stl"}, {"pattern", {{"pieces", 1001}}}}).find("pattern.pieces"),
      std::string::npos);
  EXPECT_NE(error_of(json{{"input", "a.stl"}, {"mesh", {{"height", 0}}}})
                .find("mesh.height = 0 must be > 0"),
            std::string::npos);
  EXPECT_NE(error_of(json{{"input", "a.stl"}, {"mesh", {{"height", -5}}}}).find("mesh.height"),
            std::string::npos);
  // "auto" or a number: a fixed height stays binding, any other word is refused by name.
  EXPECT_EQ(error_of(json{{"input", "a.stl"}, {"mesh", {{"height", "auto"}}}}), "");
  EXPECT_EQ(error_of(json{{"input", "a.stl"}, {"mesh", {{"height", 420}}}}), "");
  EXPECT_NE(error_of(json{{"input", "a.stl"}, {"mesh", {{"height", "tall"}}}}).find("mesh.height"),
            std::string::npos);
  EXPECT_NE(
      error_of(json{{"input", "a.stl"}, {"mesh", {{"max_height", 0}}}}).find("mesh.max_height"),
      std::string::npos);
  EXPECT_NE(error_of(json{{"input", "a.stl"}, {"mesh", {{"up", "w"}}}}).find("mesh.up"),
            std::string::npos);
  EXPECT_NE(
      error_of(json{{"input", "a.stl"}, {"render", {{"engine", "blender"}}}}).find("render.engine"),
      std::string::npos);
  EXPECT_NE(error_of(json{{"input", "a.stl"}, {"pattern", {{"pieces", "many"}}}})
                .find("must be a whole number"),
            std::string::npos);
}

TEST(Config, EveryKeyIsCheckedByItsRule) {
  // A null is not a value (JSON's merge would drop the key): the key and the fix, no crash.
  for (const char* k : {"input", "pattern.seed", "pattern.pieces", "sector.kerf"}) {
    json user = {{"input", "a.stl"}};
    user[json::json_pointer("/" + std::regex_replace(std::string(k), std::regex("\\."), "/"))] =
        nullptr;
    EXPECT_NE(error_of(user).find(std::string(k) + " = null is not a value"), std::string::npos)
        << k;
  }
  // Every key's default passes its own rule; a value of the wrong kind fails it, naming the key.
  for (const auto& k : config_keys()) {
    json user = {{"input", "a.stl"}};
    user[json::json_pointer("/" + std::regex_replace(k.key, std::regex("\\."), "/"))] =
        json::array({"x", "y"});
    EXPECT_NE(error_of(user).find(k.key + " = "), std::string::npos) << k.key;
  }
}

TEST(Config, MissingInputSaysWhatToAdd) {
  EXPECT_NE(error_of(json::object()).find("\"input\" is missing"), std::string::npos);
}

TEST(Config, MissingFileIsAnInputError) {
  EXPECT_THROW(load_config("/nonexistent/puzzle.json"), InputError);
}

// What a user sees of an error: one line of at most 300 characters with main()'s longest
// prefix, even when the output folder's path is long; the whole message goes to the log.
TEST(ErrorLine, ALongMessageIsCutToOneLineThatNamesTheWholeMessage) {
  test::TempDir dir("error-line-with-a-long-output-folder-name");
  const auto out = dir / "puzzles" / "a-museum-artefact-with-a-long-name";
  std::string message = "search: none of 500 candidates passed;\n";
  for (int i = 0; i < 40; ++i) message += fmt::format("candidate {} was too small; ", i);
  const std::string line = error_line(message, out);
  EXPECT_LE(("sherd: internal error: " + line).size(), 300u) << line;
  EXPECT_EQ(line.find('\n'), std::string::npos) << line;
  EXPECT_EQ(line.rfind("search: none of 500 candidates passed; candidate 0", 0), 0u) << line;
  EXPECT_NE(line.find((out / "logs" / "error.log").string()), std::string::npos) << line;
  std::stringstream whole;
  whole << std::ifstream(out / "logs" / "error.log").rdbuf();
  EXPECT_EQ(whole.str(), message + "\n");
  EXPECT_EQ(error_line("short\nmessage", out), "short message");
}

}  // namespace
}  // namespace sherd
