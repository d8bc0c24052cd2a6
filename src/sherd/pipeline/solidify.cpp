#include "sherd/pipeline/solidify.h"

#include <fmt/format.h>

#include "sherd/errors.h"
#include "sherd/mesh/read_mesh.h"
#include "sherd/mesh/topology.h"
#include "sherd/render/driver.h"
#include "sherd/render/engine.h"
#include "sherd/scad/emit.h"
#include "sherd/shell/repair.h"
#include "sherd/shell/shell.h"
#include "sherd/shell/shell_scad.h"

namespace sherd {

Engine configured_engine(const Config& c) {
  EngineRequest req;
  req.engine = c.at("render.engine").get<std::string>();
  req.openscad_path = c.at("render.openscad").get<std::string>();
  return find_engine(req);
}

Solidified solidify(const Config& c, const TriMesh& scan, const Layout& out, const RunFlags& flags) {
  auto say = [&](const std::string& line) { flags.report ? flags.report(line) : (void)std::fprintf(stderr, "%s\n", line.c_str()); };
  Solidified result;

  RepairOptions repair;
  repair.keep_all_components = c.at("repair.keep_all_components").get<bool>();
  repair.max_hole_size = c.at("repair.max_hole_size").get<double>();
  ScanReport scan_report;
  TriMesh repaired = repair_scan(scan, repair, &scan_report);
  result.notes = scan_report.notes;
  for (const auto& n : scan_report.notes) say("prepare: repair: " + n);

  ShellOptions opt;
  opt.thickness = c.at("shell.thickness").get<double>();
  opt.clearance = c.at("shell.clearance").get<double>();
  if (c.at("shell.voxel").is_number()) opt.voxel = c.at("shell.voxel").get<double>();
  say(fmt::format("prepare: solidifying: shell {} mm, core clearance {} mm", opt.thickness, opt.clearance));
  ShellSurfaces s = make_shell_surfaces(repaired, opt);
  result.voxel = s.voxel;
  write_stl(s.outer, out.mesh_dir() / "outer.stl");
  write_stl(s.inner, out.mesh_dir() / "inner.stl");
  write_stl(s.core, out.mesh_dir() / "core_surface.stl");
  say(fmt::format("prepare: offset surfaces at {:.2f} mm voxels: inner {} triangles, core {} triangles{}", s.voxel,
                  s.inner.triangles.size(), s.core.triangles.size(), s.mouth ? ", mouth left open" : ""));

  CoreOptions core;
  core.spindle_diameter = c.at("core.spindle_diameter").get<double>();
  core.sections = c.at("core.sections").get<int>();
  core.pin_diameter = c.at("core.pin_diameter").get<double>();
  core.pin_length = c.at("core.pin_length").get<double>();
  if (c.at("core.flat_bottom").is_number()) core.flat_bottom_z = c.at("core.flat_bottom").get<double>();
  CoreLayout layout = core_layout(s, core);

  ShellScadPaths paths;
  std::filesystem::create_directories(out.scad_dir());
  write_text_atomic(out.scad("shell_lib"), shell_library_scad());
  write_text_atomic(out.scad("shell"), shell_scad(paths));
  write_text_atomic(out.scad("core"), core_scad(paths, layout, core));
  result.core_targets.push_back("core");
  if (core.sections > 1)
    for (int k = 0; k < core.sections; ++k) {
      std::string stem = fmt::format("core_section_{}", k + 1);
      write_text_atomic(out.scad(stem), core_section_scad(k, paths, layout, core));
      result.core_targets.push_back(stem);
    }

  // The shell is a boolean of OpenSCAD's, like the pieces; they all import it.
  RenderJob job;
  job.name = "shell";
  job.scad = out.scad("shell");
  job.output = out.shell();
  job.inputs = {out.mesh_dir() / "outer.stl", out.mesh_dir() / "inner.stl", out.scad("shell_lib")};
  RenderOptions ro;
  ro.jobs = 1;
  ro.timeout_s = c.at("render.timeout").get<double>();
  ro.log_dir = out.logs_dir();
  ro.force = flags.force;
  ro.on_line = flags.report;
  Engine engine = configured_engine(c);
  auto results = render_jobs(engine, {job}, ro);
  if (!all_ok(results)) throw GeometryError(fmt::format("prepare: rendering the shell failed: {}", summary(results)));
  TriMesh shell = read_mesh(out.shell());
  TopologyReport t = analyze(shell);
  require_closed(t, out.shell().string());
  result.shell_volume = t.volume;
  say(fmt::format("prepare: shell {} ({})", out.shell().string(), t.summary()));
  return result;
}

}  // namespace sherd
