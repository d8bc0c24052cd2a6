#include "sherd/batch/index.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <fstream>
#include <limits>

#include "sherd/base/xml.h"
#include "sherd/pipeline/config.h"
#include "sherd/scad/emit.h"

namespace sherd {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;

json read_or_null(const fs::path& file) {
  std::ifstream in(file);
  if (!in) return nullptr;
  json j = json::parse(in, nullptr, false);
  return j.is_discarded() ? json(nullptr) : j;
}

double mtime_unix(const fs::path& file) {
  std::error_code ec;
  auto t = fs::last_write_time(file, ec);
  if (ec) return 0;
  auto sys = std::chrono::file_clock::to_sys(t);
  return std::chrono::duration<double>(sys.time_since_epoch()).count();
}

std::string utc_text(double unix_seconds) {
  std::time_t t = static_cast<std::time_t>(unix_seconds);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

const json* dotted(const json& tree, const std::string& a, const std::string& b) {
  if (!tree.is_object() || !tree.contains(a) || !tree[a].is_object() || !tree[a].contains(b))
    return nullptr;
  return &tree[a][b];
}

// The gates a museum checks, from the manifest and the resolved puzzle.json.
json gates_of(const json& manifest, const json& puzzle) {
  int printed = 0, pieces_ok = 0, magnets = 0, magnet_pieces = 0, short_of_magnets = 0;
  double min_size = std::numeric_limits<double>::infinity();
  int min_magnets = std::numeric_limits<int>::max();
  const json* k = dotted(puzzle, "magnets", "k_min");
  const json* enabled = dotted(puzzle, "magnets", "enabled");
  const json* size = dotted(puzzle, "search", "min_size_across");
  const int k_min = k && k->is_number() ? k->get<int>() : 1;
  const bool magnets_on = !enabled || !enabled->is_boolean() || enabled->get<bool>();
  const double size_min = size && size->is_number() ? size->get<double>() : 0.0;
  for (const json& p : manifest.value("pieces", json::array())) {
    if (!p.value("print", false)) continue;
    ++printed;
    pieces_ok += p.value("ok", false);
    if (p.contains("size_across_mm"))
      min_size = std::min(min_size, p["size_across_mm"].get<double>());
    const json m = p.value("magnets", json::object());
    const int found = m.value("found", 0);
    magnets += found;
    if (!m.value("base", false)) {
      ++magnet_pieces;
      min_magnets = std::min(min_magnets, found);
      short_of_magnets += found < k_min;
    }
  }
  json g = {{"verify", manifest.value("ok", false)},
            {"pieces",
             {{"planned", manifest.value("pattern", json::object()).value("pieces", 0)},
              {"printed", printed},
              {"ok", pieces_ok},
              {"pass", printed > 0 && pieces_ok == printed}}},
            {"core_sections", manifest.value("core", json::array()).size()}};
  g["size_across"] = {{"min_mm", std::isfinite(min_size) ? json(min_size) : json(nullptr)},
                      {"required_mm", size_min},
                      {"pass", std::isfinite(min_size) && min_size >= size_min}};
  g["magnets"] = {{"holes", magnets},
                  {"min_per_piece", magnet_pieces > 0 ? json(min_magnets) : json(nullptr)},
                  {"k_min", k_min},
                  {"enabled", magnets_on},
                  {"pass", !magnets_on || short_of_magnets == 0}};
  return g;
}

json checksums_of(const json& manifest, const char* part) {
  json out = json::object();
  for (const json& p : manifest.value(part, json::array()))
    if (p.contains("stl_checksum")) out[p.value("name", "?")] = p["stl_checksum"];
  return out;
}

}  // namespace

json collection_index(const Collection& c) {
  const BatchLayout& L = c.layout;
  json rows = json::array();
  json counts = json::object();
  double first = 0, last = 0, busy = 0;
  for (const BatchPuzzle& p : c.puzzles) {
    const fs::path out = L.puzzle_dir(p.name);
    json row = {{"name", p.name},
                {"scan", p.scan},
                {"variant", p.variant},
                {"output", fs::relative(out, L.root).string()}};
    const json status = read_or_null(L.status(p.name));
    std::string state = "pending";
    double started = 0;
    if (status.is_object()) {
      state = status.value("status", "pending");
      started = status.value("started", 0.0);
      for (const char* key : {"reason", "seconds", "host", "jobs", "exit_code", "slurm"})
        if (status.contains(key)) row[key] = status[key];
      if (started > 0) row["started"] = utc_text(started);
      if (status.contains("finished")) {
        const double f = status["finished"].get<double>();
        row["finished"] = utc_text(f);
        first = first == 0 ? started : std::min(first, started);
        last = std::max(last, f);
        busy += status.value("seconds", 0.0);
      }
    }
    row["status"] = state;
    row["up_to_date"] = needs_run(p, L).empty();
    counts[state] = counts.value(state, 0) + 1;
    // What this run made (not an earlier run's files): a manifest written since it started.
    const fs::path manifest_file = out / "manifest.json";
    if (state != "pending" && mtime_unix(manifest_file) + 1 >= started) {
      const json manifest = read_or_null(manifest_file);
      if (manifest.is_object()) {
        row["gates"] = gates_of(manifest, read_or_null(out / "puzzle.json"));
        // The count the variant asked for: the search may have built fewer (search.fewer_pieces).
        json asked = default_config_json();
        if (const json mine = read_or_null(L.config(p.name)); mine.is_object())
          asked.merge_patch(mine);
        row["gates"]["pieces"]["asked"] = asked["pattern"]["pieces"];
        row["checksums"] = {{"pieces", checksums_of(manifest, "pieces")},
                            {"core", checksums_of(manifest, "core")}};
      }
    }
    json links = json::object();
    for (const auto& [key, rel] :
         std::vector<std::pair<const char*, const char*>>{{"thumbnail", "pattern.svg"},
                                                          {"assembly", "assembly.html"},
                                                          {"viewer", "viewer.html"},
                                                          {"print", "print/print.html"},
                                                          {"manifest", "manifest.json"}})
      if (fs::exists(out / rel)) links[key] = (fs::relative(out, L.root) / rel).string();
    if (fs::exists(L.log(p.name))) links["log"] = fs::relative(L.log(p.name), L.root).string();
    row["links"] = links;
    rows.push_back(row);
  }
  json summary = {{"puzzles", c.puzzles.size()}, {"statuses", counts}};
  if (last > first) {
    summary["span_seconds"] = last - first;
    summary["busy_seconds"] = busy;
    summary["first_start"] = utc_text(first);
    summary["last_finish"] = utc_text(last);
  }
  return {
      {"collection", c.dir.string()},
      {"generated",
       utc_text(std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch())
                    .count())},
      {"summary", summary},
      {"puzzles", rows}};
}

namespace {

std::string cell_gate(const json& gate, const std::string& text) {
  const bool pass = gate.value("pass", false);
  return fmt::format("<td class=\"{}\">{}</td>", pass ? "pass" : "fail", xml_escape(text));
}

std::string link(const json& links, const char* key, const char* text) {
  if (!links.contains(key)) return "";
  return fmt::format("<a href=\"{}\">{}</a> ", xml_escape(links[key].get<std::string>()), text);
}

}  // namespace

std::string index_html(const json& index) {
  std::string rows;
  for (const json& r : index["puzzles"]) {
    const json& links = r["links"];
    const std::string state = r.value("status", "pending");
    std::string thumb = "<td></td>";
    if (links.contains("thumbnail")) {
      const std::string src = xml_escape(links["thumbnail"].get<std::string>());
      const std::string href =
          links.contains("assembly") ? xml_escape(links["assembly"].get<std::string>()) : src;
      thumb =
          fmt::format("<td><a href=\"{}\"><img src=\"{}\" alt=\"pattern\"></a></td>", href, src);
    }
    std::string gates = "<td></td><td></td><td></td>";
    if (r.contains("gates")) {
      const json& g = r["gates"];
      const json& size = g["size_across"];
      const json& mag = g["magnets"];
      gates =
          cell_gate(g["pieces"],
                    fmt::format("{} / {} pass{}", g["pieces"].value("ok", 0),
                                g["pieces"].value("printed", 0),
                                g["pieces"].value("asked", 0) != g["pieces"].value("planned", 0)
                                    ? fmt::format(" ({} asked)", g["pieces"].value("asked", 0))
                                    : "")) +
          cell_gate(size, size["min_mm"].is_number() ? fmt::format("≥ {:.1f} mm (need {:.1f})",
                                                                   size["min_mm"].get<double>(),
                                                                   size.value("required_mm", 0.0))
                                                     : "-") +
          cell_gate(mag, !mag.value("enabled", true) ? "off"
                         : mag["min_per_piece"].is_number()
                             ? fmt::format("{} holes, ≥ {} a piece", mag.value("holes", 0),
                                           mag["min_per_piece"].get<int>())
                             : fmt::format("{} holes", mag.value("holes", 0)));
    }
    const std::string time =
        r.contains("seconds") ? fmt::format("{:.0f} s", r["seconds"].get<double>()) : "";
    rows += fmt::format(
        "<tr class=\"{}\">{}<td><b>{}</b><br><small>{}{}</small></td><td class=\"state\">{}</td>"
        "<td>{}</td>{}<td>{}<br><small>{}</small></td><td>{}{}{}{}{}</td></tr>\n",
        xml_escape(state), thumb, xml_escape(r.value("name", "")), xml_escape(r.value("scan", "")),
        r.value("variant", "").empty() ? "" : xml_escape(", variant " + r.value("variant", "")),
        xml_escape(state), xml_escape(r.value("reason", "")), gates, time,
        xml_escape(r.value("host", "")), link(links, "assembly", "assembly"),
        link(links, "viewer", "viewer"), link(links, "print", "print plan"),
        link(links, "manifest", "manifest"), link(links, "log", "log"));
  }
  std::string counts;
  for (const auto& [state, n] : index["summary"]["statuses"].items())
    counts += fmt::format("{} {}, ", n.get<int>(), state);
  if (!counts.empty()) counts.resize(counts.size() - 2);
  const std::string title =
      "sherd batch: " + fs::path(index.value("collection", "")).filename().string();
  return fmt::format(
      R"(<!DOCTYPE html>
<html><head><meta charset="utf-8"><title>{0}</title>
<style>
body {{ font-family: sans-serif; margin: 1.5em; }}
table {{ border-collapse: collapse; }}
td, th {{ border: 1px solid #ccc; padding: 4px 8px; vertical-align: middle; text-align: left; }}
img {{ width: 160px; background: #fff; }}
tr.ok td.state {{ background: #d9f2d9; }}
tr.failed td.state, tr.interrupted td.state {{ background: #f8d7d7; }}
tr.running td.state, tr.pending td.state {{ background: #eee; }}
td.pass {{ color: #1a6b1a; }} td.fail {{ color: #a01010; font-weight: bold; }}
</style></head><body>
<h1>{0}</h1>
<p>{1} puzzles: {2}. Written {3} by <code>sherd batch</code>; the same table as JSON: <a href="index.json">index.json</a>.</p>
<table>
<tr><th>pattern</th><th>puzzle</th><th>status</th><th>reason</th><th>pieces</th><th>size across</th><th>magnets</th><th>time</th><th>files</th></tr>
{4}</table>
</body></html>
)",
      xml_escape(title), index["puzzles"].size(), xml_escape(counts),
      xml_escape(index.value("generated", "")), rows);
}

json write_index(const Collection& c) {
  json index = collection_index(c);
  fs::create_directories(c.layout.root);
  write_text_atomic(c.layout.index_json(), index.dump(2) + "\n");
  write_text_atomic(c.layout.index_html(), index_html(index));
  return index;
}

}  // namespace sherd
