#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace sherd {

//! One puzzle of a collection: a scan in one variant.
struct BatchPuzzle {
  std::string name;             //!< scan, or scan-variant when the collection has variants
  std::string scan;             //!< the scan's name (its file's stem, or its key in "scans")
  std::string variant;          //!< the variant's name, "" when there are none
  std::filesystem::path input;  //!< the scan (or urn profile), absolute
  nlohmann::json config;        //!< the puzzle.json the batch writes for it
  //! The resolved configuration (every default filled in) and the scan's bytes, as one
  //! checksum: a puzzle whose last run passed with the same checksum is up to date.
  std::string checksum;
};

//! Where a batch writes: ROOT/index.html, ROOT/index.json, ROOT/out/NAME (each puzzle's
//! output folder) and ROOT/batch/ (the expanded list, configurations, logs, statuses).
struct BatchLayout {
  std::filesystem::path root;

  std::filesystem::path index_html() const { return root / "index.html"; }
  std::filesystem::path index_json() const { return root / "index.json"; }
  std::filesystem::path puzzle_dir(const std::string& name) const { return root / "out" / name; }
  std::filesystem::path batch_dir() const { return root / "batch"; }
  std::filesystem::path puzzles_json() const { return batch_dir() / "puzzles.json"; }
  std::filesystem::path config(const std::string& name) const {
    return batch_dir() / "configs" / (name + ".json");
  }
  std::filesystem::path log(const std::string& name) const {
    return batch_dir() / "logs" / (name + ".log");
  }
  std::filesystem::path status(const std::string& name) const {
    return batch_dir() / "status" / (name + ".json");
  }
  std::filesystem::path slurm_dir() const { return batch_dir() / "slurm"; }
};

//! A collection folder expanded into its puzzles.
struct Collection {
  std::filesystem::path dir;  //!< the collection folder, absolute
  BatchLayout layout;
  std::vector<BatchPuzzle> puzzles;
};

//! The file extensions a scan in a collection folder is found by (lower case, with the dot).
const std::vector<std::string>& scan_extensions();

//! Reads a collection: every scan file in `dir` (scan_extensions()) and the optional
//! dir/collection.json ("defaults", "variants", "scans" with per-scan overrides, "input" or
//! "variants", and "output"); checks every puzzle's configuration against the key table.
//! `output` (may be empty) overrides where the batch writes (default: the collection
//! folder, or collection.json's "output"). Throws ConfigError / InputError naming
//! collection.json's field.
Collection read_collection(const std::filesystem::path& dir,
                           const std::filesystem::path& output = {});

//! Writes ROOT/batch/puzzles.json and every puzzle's configuration (ROOT/batch/configs/).
void write_batch_plan(const Collection& c);

//! The puzzles of ROOT/batch/puzzles.json, as write_batch_plan wrote them (what a Slurm
//! task and `--index-only` read, so that they see the list that was submitted).
Collection read_batch_plan(const BatchLayout& layout);

//! Why `p` must run: "" when it is up to date (its last run passed with the same checksum and
//! its manifest.json and every STL it names are there), else the reason, e.g. "never run".
std::string needs_run(const BatchPuzzle& p, const BatchLayout& layout);

}  // namespace sherd
