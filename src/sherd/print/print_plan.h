#pragma once

#include <filesystem>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "sherd/base/checksum.h"
#include "sherd/print/pack.h"

namespace sherd {

//! Prices for the cost line of the bill of materials (print.price.*).
struct Prices {
  std::string currency = "GBP";
  double filament_per_kg = 25.0;
  double magnet = 0.20;
  double plaster_per_kg = 4.0;
  double machine_per_hour = 0.0;
};

//! Everything `sherd print` needs, from the print.* and magnets.* keys.
struct PrintOptions {
  bool enabled = false;            //!< print.enabled: a stage of `sherd build`
  Bed bed;                         //!< print.bed
  double margin = 5;               //!< print.margin: between parts and from the bed's edge
  double overhang_deg = 45;        //!< print.overhang_deg
  double layer_height = 0.2;       //!< print.layer_height (pieces)
  double core_layer_height = 0.4;  //!< print.core_layer_height (core and its sections)
  double infill = 0.12;            //!< print.infill
  double outer_slack = 0.15;       //!< print.outer_slack
  std::string slicer;              //!< print.slicer: "" = prusa-slicer on PATH
  std::string profile;             //!< print.profile: "" = the bundled one
  bool slice = true;               //!< print.slice: false = plates (3MF) only
  double slice_timeout = 1800;     //!< print.slice_timeout, s per plate
  Prices prices;
  double magnet_diameter = 6, magnet_height = 4;  //!< magnets.diameter, magnets.height
  double hole_diameter_clearance = 0.2;           //!< magnets.diameter_clearance
  double hole_depth_clearance = 0.3;              //!< magnets.depth_clearance
  std::vector<std::string> only;  //!< plan only these parts (`sherd reprint`); empty = all
  std::string folder = "print";   //!< where in the output folder the plan goes
  //! STL to use instead of the manifest's for a part (a reprint that differs).
  std::map<std::string, std::filesystem::path> stl_for;
  double plaster_cover = 1.0;    //!< plaster over each hole, mm (sanded back)
  double plaster_density = 1.6;  //!< g/cm³ of mixed plaster
};

//! The profile bundled with sherd (print-profiles/pla_fdm.ini), as text.
const std::string& bundled_profile();

//! What `sherd print` made.
struct PrintSummary {
  int plates = 0;
  int parts = 0;
  double seconds = 0;
  double filament_g = 0;
  int magnets = 0;
  bool sliced = false;
};

//! `sherd print`: orients every printed part of the output folder `out`
//! (manifest.json), packs them on plates, writes print/plate_N.3mf, slices
//! each with PrusaSlicer (plate_N.gcode), and writes print/print.json and
//! print.html. Throws GeometryError naming a part that fits no bed and
//! EngineError naming a plate the slicer rejects (after writing the reports).
PrintSummary run_print(const std::filesystem::path& out, const PrintOptions& opt,
                       const std::function<void(const std::string&)>& say);

}  // namespace sherd
