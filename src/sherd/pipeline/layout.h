#pragma once

#include <filesystem>
#include <string>

namespace sherd {

//! Where each stage puts its files in out/NAME (DESIGN.md "Output folder").
struct Layout {
  std::filesystem::path root;

  explicit Layout(std::filesystem::path r) : root(std::move(r)) {}
  std::filesystem::path config() const { return root / "puzzle.json"; }
  std::filesystem::path manifest() const { return root / "manifest.json"; }
  std::filesystem::path mesh_dir() const { return root / "mesh"; }
  std::filesystem::path artefact() const { return mesh_dir() / "artefact.stl"; }
  std::filesystem::path shell() const { return mesh_dir() / "shell.stl"; }
  std::filesystem::path mesh_report() const { return mesh_dir() / "report.json"; }
  std::filesystem::path pattern_json() const { return root / "pattern.json"; }
  std::filesystem::path pattern_svg() const { return root / "pattern.svg"; }
  std::filesystem::path plan() const { return root / "plan.json"; }
  std::filesystem::path scad_dir() const { return root / "scad"; }
  std::filesystem::path scad(const std::string& stem) const {
    return scad_dir() / (stem + ".scad");
  }
  std::filesystem::path stl_dir() const { return root / "stl"; }
  std::filesystem::path stl(const std::string& stem) const { return stl_dir() / (stem + ".stl"); }
  std::filesystem::path logs_dir() const { return root / "logs"; }
  std::filesystem::path render_log() const { return logs_dir() / "render.json"; }
  std::filesystem::path makefile() const { return root / "Makefile"; }
};

}  // namespace sherd
