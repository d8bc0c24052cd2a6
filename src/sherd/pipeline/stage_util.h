#pragma once

// Small helpers the pipeline's stage files share (not part of the public API).
#include <fmt/format.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "sherd/base/cancel.h"
#include "sherd/base/errors.h"
#include "sherd/pipeline/layout.h"
#include "sherd/pipeline/options.h"
#include "sherd/pipeline/pipeline.h"
#include "sherd/puzzle/plan.h"
#include "sherd/render/driver.h"
#include "sherd/scad/emit.h"

namespace sherd::stage {

using nlohmann::json;
namespace fs = std::filesystem;

//! One progress line to the user.
inline void say(const RunFlags& flags, const std::string& line) {
  if (flags.report)
    flags.report(line);
  else
    std::fprintf(stderr, "%s\n", line.c_str());
}

//! Throws Interrupted when a signal cancelled some of `results` (the driver
//! has kept the finished outputs and removed the unfinished ones).
inline void throw_if_interrupted(const std::vector<JobResult>& results, const char* stage) {
  for (const auto& r : results)
    if (r.status == JobStatus::Cancelled) {
      cancel::acknowledge();
      throw Interrupted(
          fmt::format("{}: interrupted: {}; finished files kept, run the same command "
                      "again to do the rest",
                      stage, summary(results)));
    }
}

inline double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

//! Pretty JSON, written atomically.
inline void write_json(const fs::path& path, const json& j) {
  write_text_atomic(path, j.dump(2) + "\n");
}

//! A file an earlier stage wrote; the error says which stage to run.
inline json read_json(const fs::path& path, const char* stage) {
  std::ifstream in(path);
  if (!in)
    throw InputError(fmt::format("{} is missing: run `sherd {}` first", path.string(), stage));
  try {
    return json::parse(in);
  } catch (const json::parse_error& e) {
    throw InputError(fmt::format("{}: not valid JSON ({}); run `sherd {}` again", path.string(),
                                 e.what(), stage));
  }
}

inline Plan read_plan(const Layout& out) {
  return plan_from_json(read_json(out.plan(), "plan"), out.plan().string());
}

// Core and core sections made by solidify, rendered with the pieces.
inline std::vector<std::string> core_targets(const Layout& out) {
  json rep = read_json(out.mesh_report(), "prepare");
  std::vector<std::string> t;
  if (rep.contains("solidify") && rep["solidify"].contains("core_targets"))
    for (const auto& x : rep["solidify"]["core_targets"]) t.push_back(x.get<std::string>());
  return t;
}

//! assembly.html, the sheet staff assemble from: map, base pieces, magnets per piece,
//! polarity, and the pictures in pictures/ when `sherd viewer` has rendered them
//! (verify_stage.cpp).
void write_assembly_sheet(const Config& c, const Layout& out, const Plan& plan);

}  // namespace sherd::stage
