#pragma once

#include <filesystem>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace sherd {

//! What the slicer says about a plate, read from the G-code it wrote.
struct GcodeEstimate {
  double seconds = 0;                           //!< "; estimated printing time (normal mode)"
  double filament_mm = 0;                       //!< "; filament used [mm]"
  double filament_cm3 = 0;                      //!< "; filament used [cm3]"
  double filament_g = 0;                        //!< "; filament used [g]"
  double layer_height = 0;                      //!< "; layer_height"
  double height = 0;                            //!< the highest ";Z:" of a layer change, mm
  bool supports = false;                        //!< any ";TYPE:Support material" extrusion
  std::set<std::string> objects_with_supports;  //!< labelled objects that have support extrusions
  std::vector<std::string> missing;             //!< estimate comments not found
};

//! Parses PrusaSlicer's G-code comments (time "1d 2h 3m 4s", filament, the
//! support extrusions per labelled object).
GcodeEstimate parse_gcode(const std::string& gcode);

//! "2h 5m 10s" (PrusaSlicer's format) as seconds; -1 when it is not one.
double parse_duration(const std::string& text);

//! The slicer: `configured` when it is a path, else prusa-slicer on $PATH.
//! Throws EngineError naming print.slicer and bootstrap when there is none.
std::filesystem::path find_slicer(const std::string& configured);

//! The first line of `prusa-slicer --help` ("PrusaSlicer-2.5.0+..."), or "".
std::string slicer_version(const std::filesystem::path& slicer);

//! One plate to slice: its 3MF, the profile, and the options that override it.
struct SliceJob {
  std::filesystem::path input;         //!< plate_N.3mf
  std::filesystem::path gcode;         //!< plate_N.gcode
  std::filesystem::path profile;       //!< print/profile.ini
  std::vector<std::string> overrides;  //!< e.g. {"--layer-height", "0.4"}
  double timeout = 1800;
};

//! What became of a slice job; the error is the slicer's own last line.
struct SliceResult {
  bool ok = false;
  std::string error;
  std::string log;  //!< the slicer's output, for logs/
  double wall_seconds = 0;
  GcodeEstimate estimate;
  std::vector<std::string> argv;
};

//! Runs the slicer headless on one plate (the plate's layout is kept:
//! --dont-arrange) and reads the estimates from the G-code.
SliceResult slice(const std::filesystem::path& slicer, const SliceJob& job);

}  // namespace sherd
