// sherd command line: parses flags into overrides of the puzzle configuration
// and calls one stage of the pipeline, or all of them.
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "sherd/base/cancel.h"
#include "sherd/base/errors.h"
#include "sherd/batch/batch.h"
#include "sherd/fracture/pattern.h"
#include "sherd/pipeline/commands.h"
#include "sherd/pipeline/config.h"
#include "sherd/pipeline/last_good.h"
#include "sherd/pipeline/pipeline.h"
#include "sherd/pipeline/run_lock.h"

#ifndef SHERD_VERSION
#define SHERD_VERSION "0.0.0"
#endif

namespace {

struct StageOptions {
  std::string config;
  std::vector<std::string> sets;
  std::optional<std::string> input, output, kind, up, engine, openscad, centre;
  std::optional<int> pieces, jobs;
  std::optional<std::string> seed;  // text, checked by pattern.seed's rule like the file's value
  std::optional<double> height, kerf, timeout;
  bool force = false, allow_empty = false, preview = false;
};

void add_stage_options(CLI::App* cmd, StageOptions& o) {
  cmd->add_option("config", o.config, "Puzzle configuration (JSON); see `sherd config`")
      ->required();
  cmd->add_option("--set", o.sets, "Override any key: --set pattern.pieces=8 (repeatable)");
  cmd->add_option("--input", o.input, "Artefact mesh or urn profile (input)");
  cmd->add_option("-o,--output", o.output, "Output folder (output)");
  cmd->add_option("-n,--pieces", o.pieces, "Number of pieces (pattern.pieces)");
  cmd->add_option("--seed", o.seed, "Pattern seed, a whole number >= 0 or auto (pattern.seed)");
  cmd->add_option("--kind", o.kind, "voronoi or hierarchical (pattern.kind)");
  cmd->add_option("--height", o.height, "Scale the artefact to this height in mm (mesh.height)");
  cmd->add_option("--up", o.up, "Up axis of the input: x, y or z (mesh.up)");
  cmd->add_option("--centre", o.centre, "auto, interior, or x,y,z (mesh.centre)");
  cmd->add_option("--kerf", o.kerf, "Gap between pieces in mm (sector.kerf)");
  cmd->add_option("--engine", o.engine, "auto, manifold, wasm or cgal (render.engine)");
  cmd->add_option("--openscad", o.openscad, "Path of the openscad executable (render.openscad)");
  cmd->add_option("-j,--jobs", o.jobs, "Parallel render jobs, 0 = cores (render.jobs)");
  cmd->add_option("--timeout", o.timeout, "Time-out per render job in s (render.timeout)");
  cmd->add_flag("--force", o.force, "Re-render pieces that are up to date");
  cmd->add_flag("--allow-empty", o.allow_empty, "Go on when some sectors hold no material");
  cmd->add_flag("--preview", o.preview,
                "Try the pattern on an 800-triangle shell, in out/NAME-preview");
}

std::vector<std::pair<std::string, std::string>> overrides_of(const StageOptions& o) {
  std::vector<std::pair<std::string, std::string>> out;
  for (const auto& s : o.sets) {
    auto eq = s.find('=');
    if (eq == std::string::npos || eq == 0)
      throw sherd::ConfigError(
          fmt::format("--set {}: expected KEY=VALUE, e.g. --set pattern.pieces=8", s));
    out.emplace_back(s.substr(0, eq), s.substr(eq + 1));
  }
  auto str = [](const std::string& v) { return nlohmann::json(v).dump(); };
  if (o.input) out.emplace_back("input", str(*o.input));
  if (o.output) out.emplace_back("output", str(*o.output));
  if (o.kind) out.emplace_back("pattern.kind", str(*o.kind));
  if (o.up) out.emplace_back("mesh.up", str(*o.up));
  if (o.engine) out.emplace_back("render.engine", str(*o.engine));
  if (o.openscad) out.emplace_back("render.openscad", str(*o.openscad));
  if (o.centre) {
    bool word = *o.centre == "auto" || *o.centre == "interior";
    out.emplace_back("mesh.centre", word ? str(*o.centre) : "[" + *o.centre + "]");
  }
  if (o.pieces) out.emplace_back("pattern.pieces", std::to_string(*o.pieces));
  if (o.jobs) out.emplace_back("render.jobs", std::to_string(*o.jobs));
  if (o.seed) out.emplace_back("pattern.seed", *o.seed);
  if (o.height) out.emplace_back("mesh.height", fmt::format("{}", *o.height));
  if (o.kerf) out.emplace_back("sector.kerf", fmt::format("{}", *o.kerf));
  if (o.timeout) out.emplace_back("render.timeout", fmt::format("{}", *o.timeout));
  if (o.preview) out.emplace_back("mesh.preview_triangles", "800");
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"sherd: turns a 3D scan of an artefact into a 3D-printable magnetic puzzle"};
  app.set_version_flag("--version", std::string("sherd ") + SHERD_VERSION);
  app.require_subcommand(1);

  StageOptions o;
  struct Stage {
    const char* name;
    const char* help;
    std::function<bool(const sherd::Config&, const sherd::RunFlags&)> run;
  };
  auto ok = [](auto f) {
    return [f](const sherd::Config& c, const sherd::RunFlags& r) {
      f(c, r);
      return true;
    };
  };
  const std::vector<Stage> stages = {
      {"build", "Run every stage: prepare, pattern, plan, scad, render, verify", sherd::run_build},
      {"prepare", "Read, check, scale and centre the artefact; write mesh/",
       ok(sherd::run_prepare)},
      {"pattern", "Generate the fracture pattern: pattern.json, pattern.svg",
       ok(sherd::run_pattern)},
      {"search",
       "Measure many candidate patterns on the shell, rank them, draw a contact sheet (search/)",
       ok(sherd::run_search)},
      {"plan", "Build the sector of every piece and check each holds material",
       ok(sherd::run_plan)},
      {"scad", "Write the editable .scad files and the output folder's Makefile",
       ok(sherd::run_scad)},
      {"render", "Render every piece's .scad to STL with OpenSCAD, in parallel", sherd::run_render},
      {"verify", "Check the STLs (closed, inside their sectors, volumes add up); manifest.json",
       sherd::run_verify},
      {"viewer",
       "Write puzzle.glb (every printed part, named) and viewer.html (the puzzle in 3D and to "
       "play, offline). CONFIG may be the output folder itself",
       sherd::run_viewer_stage},
      {"print",
       "Orient, pack and slice the printed parts (PrusaSlicer): print/ plates, G-code, time, "
       "filament, bill of materials. CONFIG may be the output folder itself",
       sherd::run_print_stage},
  };
  const Stage* chosen = nullptr;
  for (const auto& s : stages) {
    auto* cmd = app.add_subcommand(s.name, s.help);
    add_stage_options(cmd, o);
    cmd->callback([&chosen, &s] { chosen = &s; });
  }

  sherd::UrnCommand urn;
  auto* urn_cmd =
      app.add_subcommand("urn", "Generate the procedural urn (the bundled demo artefact) as STL");
  urn_cmd
      ->add_option("profile", urn.profile,
                   "Urn profile JSON, e.g. examples/saltdean-urn/profile.json")
      ->required();
  urn_cmd->add_option("-o,--output", urn.output, "STL file to write")->required();
  urn_cmd->add_option("-t,--triangles", urn.triangles,
                      "Target triangle count (about 1 k to 1.3 M)");

  std::string reprint_out, reprint_piece;
  auto* reprint_cmd = app.add_subcommand(
      "reprint",
      "Render one piece again from its output folder alone (moved anywhere), check it "
      "against the original, and slice a plate for it (print/reprint_PIECE/)");
  reprint_cmd->add_option("out", reprint_out, "The puzzle's output folder")->required();
  reprint_cmd->add_option("piece", reprint_piece, "The piece: 3, 03 or piece_03")->required();
  reprint_cmd->add_option("--set", o.sets, "Override any key: --set print.bed=[300,300,300]");

  sherd::BatchCommand batch;
  auto* batch_cmd = app.add_subcommand(
      "batch",
      "Build every puzzle of a collection (a folder of scans and an optional collection.json) "
      "here or as a Slurm job array (--slurm), skipping those up to date; index.html");
  batch_cmd->add_option("collection", batch.collection, "The collection folder")->required();
  batch_cmd->add_option("-o,--output", batch.output,
                        "Where index.html, out/ and batch/ go (default: the collection folder)");
  batch_cmd->add_option("-j,--jobs", batch.jobs, "render.jobs of every build (default: its own)");
  batch_cmd->add_flag("--force", batch.force, "Build every puzzle, up to date or not");
  batch_cmd->add_flag("--dry-run", batch.dry_run, "Only say which puzzles would run, and why");
  batch_cmd->add_flag("--slurm", batch.slurm, "Submit to Slurm: one array task per puzzle");
  batch_cmd->add_flag("--no-wait", batch.no_wait, "With --slurm: return once submitted");
  batch_cmd->add_option("--sbatch", batch.sbatch_args,
                        "With --slurm: an sbatch option, e.g. --sbatch=--cpus-per-task=4 "
                        "(repeatable)");
  batch_cmd->add_flag("--index-only", batch.index_only,
                      "Only write index.html and index.json from what has run");
  batch_cmd->add_option("--task", batch.task, "(Slurm's array task) build puzzle N")->group("");
  batch_cmd->add_option("--after-array", batch.after_array, "(the index job) array ended")
      ->group("");

  sherd::ConfigCommand config_cmd;
  auto* cfg =
      app.add_subcommand("config", "Print every configuration key with its default and meaning");
  cfg->add_flag("--json", config_cmd.json, "Print the defaults as one JSON document");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }

  std::filesystem::path
      out_dir;  // known once the configuration is read: long errors go to its logs/
  try {
    if (urn_cmd->parsed()) return sherd::run_urn_command(urn);
    if (cfg->parsed()) return sherd::run_config_command(config_cmd);
    if (batch_cmd->parsed()) return sherd::run_batch_command(batch);
    if (reprint_cmd->parsed()) {
      auto overrides = overrides_of(o);
      overrides.emplace_back("output", nlohmann::json(reprint_out).dump());
      sherd::Config config =
          sherd::load_config(std::filesystem::path(reprint_out) / "puzzle.json", overrides);
      out_dir = config.output();
      return sherd::run_reprint(config, reprint_piece, sherd::RunFlags{}) ? 0 : 1;
    }
    // `sherd verify OUT`: an output folder stands for its own resolved puzzle.json,
    // and OUT/puzzle.json for that folder wherever it was moved (its "output" says
    // where it was made).
    auto overrides = overrides_of(o);
    if (std::filesystem::is_directory(o.config))
      o.config = (std::filesystem::path(o.config) / "puzzle.json").string();
    if (const auto folder = std::filesystem::path(o.config).parent_path();
        !o.output && std::filesystem::exists(folder / "mesh" / "report.json") &&
        std::filesystem::path(o.config).filename() == "puzzle.json")
      overrides.emplace_back("output",
                             nlohmann::json(folder.empty() ? "." : folder.string()).dump());
    sherd::Config config = sherd::load_config(o.config, overrides);
    if (o.preview && !o.output)  // a preview never overwrites the full-resolution puzzle
      config.values["output"] = config.at("output").get<std::string>() + "-preview";
    out_dir = config.output();
    const sherd::RunLock lock(out_dir);  // one run per output folder at a time
    // Ctrl-C or SIGTERM stops every stage (cancel.h); what a stop leaves half-written goes.
    sherd::cancel::install();
    sherd::cancel::on_backstop(sherd::cancel::Step::RemoveTemporaries,
                               [out_dir] { sherd::remove_temporaries(out_dir); });
    sherd::LastGoodOutput::put_back_after_dead_build(
        out_dir, [](const std::string& line) { std::fprintf(stderr, "%s\n", line.c_str()); });
    sherd::RunFlags flags;
    flags.force = o.force;
    flags.allow_empty = o.allow_empty;
    return chosen->run(config, flags) ? 0 : 1;
  } catch (const sherd::Interrupted& e) {
    if (!out_dir.empty()) sherd::remove_temporaries(out_dir);
    std::fprintf(stderr, "sherd: %s\n", sherd::error_line(e.what(), out_dir).c_str());
    return 130;
  } catch (const sherd::Error& e) {
    std::fprintf(stderr, "sherd: error: %s\n", sherd::error_line(e.what(), out_dir).c_str());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "sherd: internal error: %s\n",
                 sherd::error_line(e.what(), out_dir).c_str());
    return 3;
  }
}
