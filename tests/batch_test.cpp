// sherd batch: a collection expanded into puzzles, up-to-date checks, the index.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "sherd/base/errors.h"
#include "sherd/batch/collection.h"
#include "sherd/batch/index.h"
#include "sherd/batch/run_puzzle.h"
#include "temp_dir.h"

namespace sherd {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

void write(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream(p) << text;
}

const char* kTriangle =
    "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\n"
    "vertex 0 1 0\nendloop\nendfacet\nendsolid t\n";

class BatchCollection : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = test::fresh_dir("batch");
    write(dir_ / "amphora.stl", kTriangle);
    write(dir_ / "bust.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
    write(dir_ / "notes.txt", "not a scan");
  }
  void spec(const json& j) { write(dir_ / "collection.json", j.dump()); }
  std::string error_of(const json& j) {
    spec(j);
    try {
      read_collection(dir_);
    } catch (const Error& e) {
      return e.what();
    }
    return "";
  }
  fs::path dir_;
};

TEST_F(BatchCollection, WithoutCollectionJsonEveryScanIsOnePuzzle) {
  Collection c = read_collection(dir_);
  ASSERT_EQ(c.puzzles.size(), 2u);
  EXPECT_EQ(c.puzzles[0].name, "amphora");
  EXPECT_EQ(c.puzzles[1].name, "bust");
  EXPECT_EQ(c.puzzles[1].config["output"], (dir_ / "out" / "bust").string());
  EXPECT_EQ(c.layout.index_html(), dir_ / "index.html");
}

TEST_F(BatchCollection, DefaultsThenScanThenVariant) {
  spec({{"defaults", {{"pattern", {{"pieces", 6}, {"kind", "voronoi"}}}, {"mesh", {{"up", "z"}}}}},
        {"variants", {{{"name", "4"}, {"pattern", {{"pieces", 4}}}}, {{"name", "default"}}}},
        {"scans", {{"bust", {{"mesh", {{"up", "y"}}}}}}}});
  Collection c = read_collection(dir_);
  ASSERT_EQ(c.puzzles.size(), 4u);
  EXPECT_EQ(c.puzzles[0].name, "amphora-4");
  EXPECT_EQ(c.puzzles[0].config["pattern"]["pieces"], 4);
  EXPECT_EQ(c.puzzles[1].name, "amphora-default");
  EXPECT_EQ(c.puzzles[1].config["pattern"]["pieces"], 6);
  EXPECT_EQ(c.puzzles[1].config["mesh"]["up"], "z");
  EXPECT_EQ(c.puzzles[3].name, "bust-default");
  EXPECT_EQ(c.puzzles[3].config["mesh"]["up"], "y");
  EXPECT_EQ(c.puzzles[3].variant, "default");
  EXPECT_NE(c.puzzles[0].checksum, c.puzzles[1].checksum);
}

TEST_F(BatchCollection, ScanVariantsReplaceTheCollectionsAndInputAddsAScan) {
  write(dir_ / "profiles" / "urn.json", "{}");
  spec({{"variants", {{{"name", "9"}, {"pattern", {{"pieces", 9}}}}}},
        {"scans",
         {{"urn", {{"input", "profiles/urn.json"}, {"mesh", {{"triangles", 2000}}}}},
          {"bust",
           {{"variants",
             {{{"name", "3"}, {"pattern", {{"pieces", 3}}}},
              {{"name", "5"}, {"pattern", {{"pieces", 5}}}}}}}}}}});
  Collection c = read_collection(dir_);
  std::vector<std::string> names;
  for (const auto& p : c.puzzles) names.push_back(p.name);
  EXPECT_EQ(names, (std::vector<std::string>{"amphora-9", "bust-3", "bust-5", "urn-9"}));
  EXPECT_EQ(c.puzzles[3].input, dir_ / "profiles" / "urn.json");
}

TEST_F(BatchCollection, ChecksumFollowsTheScansBytesAndTheResolvedDefaults) {
  const std::string before = read_collection(dir_).puzzles[0].checksum;
  EXPECT_EQ(read_collection(dir_).puzzles[0].checksum, before);
  write(dir_ / "amphora.stl", std::string(kTriangle) + "\n");
  const std::string rescanned = read_collection(dir_).puzzles[0].checksum;
  EXPECT_NE(rescanned, before);
  spec({{"defaults", {{"pattern", {{"pieces", 16}}}}}});  // the default itself: no change
  EXPECT_EQ(read_collection(dir_).puzzles[0].checksum, rescanned);
  spec({{"defaults", {{"pattern", {{"pieces", 12}}}}}});
  EXPECT_NE(read_collection(dir_).puzzles[0].checksum, rescanned);
}

TEST_F(BatchCollection, ErrorsNameCollectionJsonAndTheField) {
  EXPECT_THAT(error_of({{"defualts", json::object()}}),
              ::testing::HasSubstr("collection.json: unknown key \"defualts\""));
  EXPECT_THAT(error_of({{"defaults", {{"output", "x"}}}}),
              ::testing::HasSubstr("defaults.output: the batch names every puzzle"));
  EXPECT_THAT(error_of({{"variants", {{{"pattern", {{"pieces", 4}}}}}}}),
              ::testing::HasSubstr("variants[0]: a variant is an object with a \"name\""));
  EXPECT_THAT(error_of({{"scans", {{"vase", {{"mesh", {{"up", "y"}}}}}}}}),
              ::testing::HasSubstr("scans.vase: no scan file vase.*"));
  EXPECT_THAT(error_of({{"variants", {{{"name", "big"}, {"pattern", {{"pieces", 5000}}}}}}}),
              ::testing::AllOf(::testing::HasSubstr("collection.json (scan amphora, variant big)"),
                               ::testing::HasSubstr("pattern.pieces = 5000 is out of range")));
}

TEST_F(BatchCollection, UpToDateOnlyAfterAPassWithTheSameChecksumAndItsFiles) {
  Collection c = read_collection(dir_);
  const BatchPuzzle& p = c.puzzles[0];
  EXPECT_EQ(needs_run(p, c.layout), "never run");
  write(c.layout.status(p.name), json({{"status", "failed"}, {"checksum", p.checksum}}).dump());
  EXPECT_EQ(needs_run(p, c.layout), "its last run ended failed");
  write(c.layout.status(p.name), json({{"status", "ok"}, {"checksum", "other"}}).dump());
  EXPECT_EQ(needs_run(p, c.layout), "its configuration or scan changed");
  write(c.layout.status(p.name), json({{"status", "ok"}, {"checksum", p.checksum}}).dump());
  EXPECT_EQ(needs_run(p, c.layout), "its manifest.json is missing");
  const fs::path out = c.layout.puzzle_dir(p.name);
  write(out / "manifest.json",
        json({{"pieces",
               {{{"name", "piece_01"}, {"stl", "stl/piece_01.stl"}, {"stl_checksum", "0123"}}}}})
            .dump());
  EXPECT_EQ(needs_run(p, c.layout), "stl/piece_01.stl is missing");
  write(out / "stl" / "piece_01.stl", kTriangle);
  EXPECT_EQ(needs_run(p, c.layout), "");
}

TEST_F(BatchCollection, IndexHasStatusesGatesChecksumsAndLinks) {
  Collection c = read_collection(dir_);
  write_batch_plan(c);
  const BatchPuzzle& done = c.puzzles[0];
  const fs::path out = c.layout.puzzle_dir(done.name);
  write(c.layout.status(done.name), json({{"status", "ok"},
                                          {"checksum", done.checksum},
                                          {"started", 1.0},
                                          {"finished", 31.0},
                                          {"seconds", 30.0},
                                          {"host", "node<1>"}})
                                        .dump());
  write(out / "puzzle.json",
        json({{"magnets", {{"k_min", 2}}}, {"search", {{"min_size_across", 50.8}}}}).dump());
  json piece = {
      {"name", "piece_01"}, {"stl", "stl/piece_01.stl"}, {"stl_checksum", "aa"},     {"ok", true},
      {"print", true},      {"size_across_mm", 60.0},    {"magnets", {{"found", 3}}}};
  json small = piece;
  small["name"] = "piece_02";
  small["stl_checksum"] = "bb";
  small["size_across_mm"] = 40.0;
  small["magnets"]["found"] = 1;
  write(out / "manifest.json", json({{"ok", true},
                                     {"pattern", {{"pieces", 2}}},
                                     {"pieces", {piece, small}},
                                     {"core", {{{"name", "core"}, {"stl_checksum", "cc"}}}}})
                                   .dump());
  write(out / "pattern.svg", "<svg/>");
  write(out / "assembly.html", "<html/>");
  write(c.layout.puzzle_dir(c.puzzles[1].name) / "manifest.json", "{}");  // no status: pending

  const json index = write_index(c);
  ASSERT_EQ(index["puzzles"].size(), 2u);
  const json& row = index["puzzles"][0];
  EXPECT_EQ(row["status"], "ok");
  EXPECT_EQ(row["gates"]["pieces"]["printed"], 2);
  EXPECT_EQ(row["gates"]["pieces"]["asked"], 16);  // pattern.pieces' default
  EXPECT_EQ(row["gates"]["size_across"]["min_mm"], 40.0);
  EXPECT_FALSE(row["gates"]["size_across"]["pass"]);
  EXPECT_EQ(row["gates"]["magnets"]["holes"], 4);
  EXPECT_FALSE(row["gates"]["magnets"]["pass"]);  // piece_02 has 1 of k_min 2
  EXPECT_EQ(row["checksums"]["pieces"]["piece_02"], "bb");
  EXPECT_EQ(row["checksums"]["core"]["core"], "cc");
  EXPECT_EQ(row["links"]["assembly"], "out/amphora/assembly.html");
  EXPECT_FALSE(row["links"].contains("viewer"));
  EXPECT_EQ(index["puzzles"][1]["status"], "pending");
  EXPECT_FALSE(index["puzzles"][1].contains("gates"));
  EXPECT_EQ(index["summary"]["statuses"]["ok"], 1);
  EXPECT_EQ(index["summary"]["span_seconds"], 30.0);
  std::ifstream html(c.layout.index_html());
  const std::string page((std::istreambuf_iterator<char>(html)), {});
  EXPECT_THAT(page, ::testing::HasSubstr("node&lt;1&gt;"));
  EXPECT_THAT(page, ::testing::HasSubstr("src=\"out/amphora/pattern.svg\""));
  EXPECT_THAT(page, ::testing::HasSubstr("2 / 2 pass (16 asked)"));
}

TEST(BatchFailureReason, TheBuildsOwnErrorLineElseTheManifestsFirstProblem) {
  EXPECT_EQ(failure_reason(2, "prepare: read x\nsherd: error: x.stl: holds points\n", ""),
            "x.stl: holds points");
  const fs::path m = test::fresh_dir("batch-reason") / "manifest.json";
  std::ofstream(m) << json(
                          {{"pieces",
                            {{{"name", "piece_01"}, {"ok", true}},
                             {{"name", "piece_02"}, {"ok", false}, {"problems", {"in 2 parts"}}}}}})
                          .dump();
  EXPECT_EQ(failure_reason(1, "verify: FAIL\n", m), "verify: piece_02: in 2 parts");
  fs::remove(m);
}

}  // namespace
}  // namespace sherd
