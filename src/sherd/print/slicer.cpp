#include "sherd/print/slicer.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <fstream>
#include <regex>
#include <sstream>

#include "sherd/base/errors.h"
#include "sherd/render/process.h"

namespace sherd {
namespace {

std::string value_after(const std::string& line) {
  auto eq = line.find('=');
  if (eq == std::string::npos) return "";
  std::string v = line.substr(eq + 1);
  v.erase(0, v.find_first_not_of(' '));
  while (!v.empty() && (v.back() == '\r' || v.back() == ' ')) v.pop_back();
  return v;
}

bool starts_with(const std::string& s, const char* prefix) { return s.rfind(prefix, 0) == 0; }

// The slicer's last line that is not a progress or log line: its error.
std::string last_message(const std::string& log) {
  std::istringstream in(log);
  std::string line, last;
  while (std::getline(in, line)) {
    if (line.empty() || line.find("] [trace]") != std::string::npos ||
        line.find("] [info]") != std::string::npos || line.find("] [debug]") != std::string::npos ||
        line.find(" => ") != std::string::npos)
      continue;
    last = line;
  }
  return last;
}

}  // namespace

double parse_duration(const std::string& text) {
  static const std::regex part(R"((\d+)\s*([dhms]))");
  double s = 0;
  bool any = false;
  for (auto it = std::sregex_iterator(text.begin(), text.end(), part); it != std::sregex_iterator();
       ++it) {
    const double n = std::stod((*it)[1]);
    const char u = (*it)[2].str()[0];
    s += n * (u == 'd' ? 86400 : u == 'h' ? 3600 : u == 'm' ? 60 : 1);
    any = true;
  }
  return any ? s : -1;
}

GcodeEstimate parse_gcode(const std::string& gcode) {
  GcodeEstimate e;
  bool time = false, mm = false, cm3 = false, g = false;
  std::string object;  // the labelled object being printed, if any
  std::istringstream in(gcode);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] != ';') continue;
    if (starts_with(line, ";Z:")) {
      e.height = std::max(e.height, std::stod(line.substr(3)));
    } else if (starts_with(line, ";TYPE:Support material")) {
      e.supports = true;
      if (!object.empty()) e.objects_with_supports.insert(object);
    } else if (starts_with(line, "; printing object ")) {
      object = line.substr(18);
      object = object.substr(0, object.find(" id:"));
    } else if (starts_with(line, "; stop printing object")) {
      object.clear();
    } else if (starts_with(line, "; estimated printing time (normal mode)")) {
      e.seconds = parse_duration(value_after(line));
      time = e.seconds >= 0;
    } else if (starts_with(line, "; filament used [mm]")) {
      e.filament_mm = std::stod(value_after(line)), mm = true;
    } else if (starts_with(line, "; filament used [cm3]")) {
      e.filament_cm3 = std::stod(value_after(line)), cm3 = true;
    } else if (starts_with(line, "; filament used [g]")) {
      e.filament_g = std::stod(value_after(line)), g = true;
    } else if (starts_with(line, "; layer_height =")) {
      e.layer_height = std::stod(value_after(line));
    }
  }
  if (!time) e.missing.push_back("estimated printing time (normal mode)");
  if (!mm) e.missing.push_back("filament used [mm]");
  if (!cm3) e.missing.push_back("filament used [cm3]");
  if (!g) e.missing.push_back("filament used [g] (set filament_density in the profile)");
  return e;
}

std::filesystem::path find_slicer(const std::string& configured) {
  if (!configured.empty()) {
    if (std::filesystem::exists(configured)) return std::filesystem::absolute(configured);
    if (auto p = find_on_path(configured)) return *p;
    throw EngineError(
        fmt::format("print.slicer = \"{}\": no such program; give the path of "
                    "prusa-slicer, or leave it empty to use the one on PATH",
                    configured));
  }
  if (auto p = find_on_path("prusa-slicer")) return *p;
  throw EngineError(
      "no slicer found: prusa-slicer is not on PATH; run scripts/bootstrap.sh (it installs "
      "Debian's "
      "prusa-slicer) or set print.slicer to its path");
}

std::string slicer_version(const std::filesystem::path& slicer) {
  CaptureResult r = run_capture({slicer.string(), "--help"}, 60);
  std::istringstream in(r.output);
  std::string line;
  while (std::getline(in, line))
    if (line.find("PrusaSlicer-") != std::string::npos || line.find("Slic3r") == 0) {
      return line.substr(0, line.find(' '));
    }
  return "";
}

SliceResult slice(const std::filesystem::path& slicer, const SliceJob& job) {
  SliceResult r;
  r.argv = {slicer.string(), "--export-gcode", "--dont-arrange", "--load", job.profile.string()};
  r.argv.insert(r.argv.end(), job.overrides.begin(), job.overrides.end());
  const std::filesystem::path tmp = job.gcode.string() + ".tmp.gcode";
  r.argv.insert(r.argv.end(), {"--output", tmp.string(), job.input.string()});
  std::error_code ec;
  std::filesystem::remove(tmp, ec);
  const auto t0 = std::chrono::steady_clock::now();
  CaptureResult c = run_capture(r.argv, job.timeout);
  r.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.log = c.output;
  if (c.timed_out) {
    r.error =
        fmt::format("the slicer did not finish in {:.0f} s (print.slice_timeout)", job.timeout);
    return r;
  }
  if (c.exit_code != 0 || !std::filesystem::exists(tmp)) {
    std::string msg = last_message(c.output);
    r.error = fmt::format("the slicer rejected it (exit code {}): {}", c.exit_code,
                          msg.empty() ? std::string("no message") : msg);
    std::filesystem::remove(tmp, ec);
    return r;
  }
  std::ifstream in(tmp, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  r.estimate = parse_gcode(text.str());
  if (!r.estimate.missing.empty()) {
    r.error = fmt::format("the G-code has no \"{}\" comment", r.estimate.missing.front());
    return r;
  }
  std::filesystem::rename(tmp, job.gcode, ec);
  if (ec) {
    r.error = fmt::format("cannot write {}: {}", job.gcode.string(), ec.message());
    return r;
  }
  r.ok = true;
  return r;
}

}  // namespace sherd
