#include "sherd/print/report.h"

#include <fmt/format.h>

#include "sherd/base/xml.h"

namespace sherd {
namespace {

using nlohmann::json;

std::string str(const json& j, const char* key) {
  return j.contains(key) ? j[key].get<std::string>() : "";
}
double num(const json& j, const char* key) { return j.contains(key) ? j[key].get<double>() : 0.0; }

// Top view of one plate: the bed and each part's footprint rectangle, to scale.
std::string plate_svg(const json& plate, const json& parts, const json& bed) {
  const double bx = bed[0].get<double>(), by = bed[1].get<double>();
  const double s = 1.2;  // px per mm
  std::string svg = fmt::format(
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{:.0f}\" height=\"{:.0f}\" viewBox=\"-2 "
      "-2 {:.0f} {:.0f}\">"
      "<rect x=\"0\" y=\"0\" width=\"{:.1f}\" height=\"{:.1f}\" class=\"bed\"/>",
      bx * s + 4, by * s + 4, bx * s + 4, by * s + 4, bx * s, by * s);
  for (const json& p : parts) {
    if (p.contains("error") || p["plate"] != plate["name"]) continue;
    const double x = p["position_mm"][0].get<double>(), y = p["position_mm"][1].get<double>();
    const double w = p["size_mm"][0].get<double>(), d = p["size_mm"][1].get<double>();
    const bool sup = p.value("supports", false);
    // The bed's y runs up; the picture's down.
    svg += fmt::format(
        "<rect x=\"{:.1f}\" y=\"{:.1f}\" width=\"{:.1f}\" height=\"{:.1f}\" "
        "class=\"part{}\"><title>{} {:.0f} × {:.0f} × "
        "{:.0f} mm</title></rect><text x=\"{:.1f}\" y=\"{:.1f}\">{}</text>",
        x * s, (by - y - d) * s, w * s, d * s, sup ? " sup" : "", xml_escape(str(p, "name")), w, d,
        p["size_mm"][2].get<double>(), (x + w / 2) * s, (by - y - d / 2) * s + 4,
        xml_escape(str(p, "name").substr(str(p, "name").find('_') + 1)));
  }
  return svg + "</svg>";
}

}  // namespace

std::string print_html(const json& j) {
  const json& t = j["totals"];
  const json& bill = j["bill"];
  const json& cost = j["cost"];
  const std::string cur = xml_escape(str(cost, "currency"));
  std::string h;
  h += "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n";
  h += fmt::format("<title>{} — print plan</title>\n", xml_escape(str(j, "puzzle")));
  h += "<style>body{font:14px/1.4 "
       "sans-serif;margin:2em;max-width:70em}table{border-collapse:collapse;margin:1em 0}"
       "td,th{border:1px solid #ccc;padding:.25em .6em;text-align:left}td.n{text-align:right}"
       ".bed{fill:#f4f4f4;stroke:#888}.part{fill:#cfe3f7;stroke:#36c}.sup{fill:#f7dccf;stroke:#c63}"
       "svg text{font-size:11px;text-anchor:middle}.plates{display:flex;flex-wrap:wrap;gap:1.5em}"
       ".err{color:#b00}</style></head><body>\n";
  h += fmt::format("<h1>{} — print plan</h1>\n", xml_escape(str(j, "puzzle")));
  const json& st = j["settings"];
  h += fmt::format(
      "<p>PLA on an FDM printer, bed {:.0f} × {:.0f} × {:.0f} mm; pieces at {} mm layers, core at "
      "{} mm, {:.0f} % "
      "infill, supports under overhangs steeper than {:.0f}° (paper, section 4.5). Sliced by {} "
      "with "
      "<code>{}</code>; the times and filament are the slicer's own estimates.</p>\n",
      st["bed_mm"][0].get<double>(), st["bed_mm"][1].get<double>(), st["bed_mm"][2].get<double>(),
      num(st, "layer_height_mm"), num(st, "core_layer_height_mm"), 100 * num(st, "infill"),
      num(st, "overhang_deg"), xml_escape(j["slicer"].value("version", std::string("no slicer"))),
      xml_escape(str(j, "profile")));
  for (const json& e : j["errors"])
    h += fmt::format("<p class=\"err\">Error: {}</p>\n", xml_escape(e.get<std::string>()));

  h += fmt::format(
      "<h2>Totals</h2>\n<table><tr><th>plates</th><td class=\"n\">{}</td></tr>"
      "<tr><th>parts</th><td class=\"n\">{}</td></tr><tr><th>print time</th><td class=\"n\">{} "
      "({:.1f} h)</td></tr><tr><th>filament</th><td class=\"n\">{:.1f} m, {:.0f} "
      "g</td></tr></table>\n",
      t["plates"].get<int>(), t["parts"].get<int>(), xml_escape(str(t, "time")), num(t, "hours"),
      num(t, "filament_m"), num(t, "filament_g"));

  h += "<h2>Plates</h2>\n<table><tr><th>plate</th><th>parts</th><th>layer</th><th>time</"
       "th><th>filament</th>"
       "<th>supports</th><th>files</th></tr>\n";
  for (const json& p : j["plates"]) {
    std::string names;
    for (const json& n : p["parts"])
      names += (names.empty() ? "" : ", ") + xml_escape(n.get<std::string>());
    std::string sup =
        p.contains("supports")
            ? (p["supports"].get<bool>()
                   ? "yes (" + std::to_string(p["parts_with_supports"].size()) + " parts)"
                   : "no")
            : "";
    h += fmt::format(
        "<tr><td>{}</td><td>{}</td><td class=\"n\">{} mm</td><td class=\"n\">{}</td><td "
        "class=\"n\">{}</td><td>{}</td>"
        "<td><a href=\"{}\">3mf</a>{}</td></tr>\n",
        xml_escape(str(p, "name")), names, num(p, "layer_height_mm"),
        p.contains("error") ? "<span class=\"err\">" + xml_escape(str(p, "error")) + "</span>"
                            : xml_escape(str(p, "time")),
        p.contains("filament_g")
            ? fmt::format("{:.1f} m, {:.0f} g", num(p, "filament_m"), num(p, "filament_g"))
            : "",
        sup, xml_escape(p["name"].get<std::string>() + ".3mf"),
        p.contains("gcode")
            ? fmt::format(" <a href=\"{}.gcode\">gcode</a>", xml_escape(str(p, "name")))
            : "");
  }
  h += "</table>\n<div class=\"plates\">\n";
  for (const json& p : j["plates"])
    h += fmt::format(
        "<figure>{}<figcaption>{} (blue: no supports, orange: supports)</figcaption></figure>\n",
        plate_svg(p, j["parts"], st["bed_mm"]), xml_escape(str(p, "name")));
  h += "</div>\n";

  h += "<h2>Parts</h2>\n<table><tr><th>part</th><th>plate</th><th>size on the "
       "bed</th><th>overhang</th>"
       "<th>as modelled</th><th>outer face on supports</th><th>magnets</th></tr>\n";
  for (const json& p : j["parts"])
    if (p.contains("error"))
      h += fmt::format("<tr><td>{}</td><td colspan=\"6\" class=\"err\">{}</td></tr>\n",
                       xml_escape(str(p, "name")), xml_escape(str(p, "error")));
    else
      h += fmt::format(
          "<tr><td>{}</td><td>{}</td><td class=\"n\">{:.0f} × {:.0f} × {:.0f} mm</td><td "
          "class=\"n\">{:.0f} mm²</td>"
          "<td class=\"n\">{:.0f} mm²</td><td class=\"n\">{:.0f} mm²</td><td "
          "class=\"n\">{}</td></tr>\n",
          xml_escape(str(p, "name")), xml_escape(str(p, "plate")), p["size_mm"][0].get<double>(),
          p["size_mm"][1].get<double>(), p["size_mm"][2].get<double>(), num(p, "overhang_mm2"),
          num(p, "overhang_as_modelled_mm2"), num(p, "outer_on_supports_mm2"),
          p.value("magnets", 0));
  h += "</table>\n";

  const json& m = bill["magnets"];
  h += fmt::format(
      "<h2>Bill of materials</h2>\n<table><tr><th>PLA filament</th><td class=\"n\">{:.3f} kg "
      "({:.0f} m)</td><td>{}</td>"
      "</tr><tr><th>magnets</th><td class=\"n\">{}</td><td>{}: {} in the pieces, {} in the core. "
      "{}.</td></tr>"
      "<tr><th>plaster</th><td class=\"n\">{:.0f} g</td><td>{} holes: {}</td></tr></table>\n",
      num(bill["filament"], "kg"), num(bill["filament"], "m"),
      xml_escape(str(bill["filament"], "material")), m["count"].get<int>(),
      xml_escape(str(m, "size")), m["in_pieces"].get<int>(), m["in_core"].get<int>(),
      xml_escape(str(m, "polarity")), num(bill["plaster"], "g"),
      bill["plaster"]["holes"].get<int>(), xml_escape(str(bill["plaster"], "how")));
  const json& pr = cost["prices"];
  h += fmt::format(
      "<h2>Cost</h2>\n<table><tr><th>filament</th><td class=\"n\">{:.2f} {}</td><td>at {} "
      "{}/kg</td></tr>"
      "<tr><th>magnets</th><td class=\"n\">{:.2f} {}</td><td>at {} {} each</td></tr>"
      "<tr><th>plaster</th><td class=\"n\">{:.2f} {}</td><td>at {} {}/kg</td></tr>"
      "<tr><th>printer time</th><td class=\"n\">{:.2f} {}</td><td>at {} {}/h</td></tr>"
      "<tr><th>total</th><td class=\"n\"><b>{:.2f} {}</b></td><td>prices: the print.price.* "
      "keys</td></tr></table>\n",
      num(cost, "filament"), cur, num(pr, "filament_per_kg"), cur, num(cost, "magnets"), cur,
      num(pr, "magnet"), cur, num(cost, "plaster"), cur, num(pr, "plaster_per_kg"), cur,
      num(cost, "machine"), cur, num(pr, "machine_per_hour"), cur, num(cost, "total"), cur);
  h += "</body></html>\n";
  return h;
}

}  // namespace sherd
