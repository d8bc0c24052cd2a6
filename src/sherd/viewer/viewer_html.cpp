#include "sherd/viewer/viewer_html.h"

#include <fmt/format.h>

#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "sherd/base/errors.h"
#include "sherd/base/roots.h"
#include "sherd/base/xml.h"

namespace sherd {

std::string viewer_page_template();  // viewer_page.cpp, generated from viewer_page.html

namespace {

namespace fs = std::filesystem;

std::optional<std::string> slurp(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string trim(const std::string& s) {
  const auto a = s.find_first_not_of(" \t\r\n");
  if (a == std::string::npos) return "";
  return s.substr(a, s.find_last_not_of(" \t\r\n") - a + 1);
}

void replace_once(std::string& text, const std::string& key, const std::string& value) {
  const auto at = text.find(key);
  if (at == std::string::npos)
    throw Error(fmt::format("viewer page template has no {} (internal error)", key));
  text.replace(at, key.size(), value);
}

}  // namespace

std::optional<ThreeSources> read_three(const fs::path& root) {
  const fs::path dir = root / "node_modules" / "three";
  auto module_js = slurp(dir / "build" / "three.module.min.js");
  auto orbit = slurp(dir / "examples" / "jsm" / "controls" / "OrbitControls.js");
  auto package = slurp(dir / "package.json");
  if (!module_js || !orbit || !package) return std::nullopt;
  ThreeSources t;
  try {
    t.version = nlohmann::json::parse(*package).value("version", "");
  } catch (const nlohmann::json::exception&) {
  }
  t.module_js = std::move(*module_js);
  t.orbit_controls = std::move(*orbit);
  return t;
}

fs::path find_three_root() {
  const auto has_three = [](const fs::path& d) {
    return fs::is_regular_file(d / "node_modules" / "three" / "build" / "three.module.min.js");
  };
  for (const SherdRoot& root : sherd_roots(has_three))  // a wrong SHERD_ROOT is passed over
    if (has_three(root.dir)) return root.dir;
  return {};
}

std::string three_classic_script(const ThreeSources& three) {
  // three.module.min.js ends with one `export{a as B,...};`: it becomes the object returned.
  const std::string& m = three.module_js;
  const auto ex = m.rfind("export{");
  const auto close = ex == std::string::npos ? ex : m.find('}', ex);
  if (close == std::string::npos)
    throw Error(fmt::format(
        "node_modules/three {}: build/three.module.min.js has no final export list; sherd's viewer "
        "expects the three.js pinned in package-lock.json (run scripts/bootstrap.sh)",
        three.version));
  std::string exports;
  std::stringstream list(m.substr(ex + 7, close - ex - 7));
  for (std::string item; std::getline(list, item, ',');) {
    item = trim(item);
    if (item.empty()) continue;
    const auto as = item.find(" as ");
    const std::string local = as == std::string::npos ? item : trim(item.substr(0, as));
    const std::string name = as == std::string::npos ? item : trim(item.substr(as + 4));
    exports += fmt::format("{}:{},", name, local);
  }
  std::string out =
      "window.THREE=(function(){\n" + m.substr(0, ex) + "\nreturn {" + exports + "};\n})();\n";
  // OrbitControls: `import {...} from 'three';` and `export { OrbitControls };`.
  std::string oc = three.orbit_controls;
  const auto imp = oc.find("import {");
  const auto from = oc.find("} from 'three';");
  const auto exp = oc.find("export { OrbitControls };");
  if (imp == std::string::npos || from == std::string::npos || exp == std::string::npos)
    throw Error(fmt::format(
        "node_modules/three {}: examples/jsm/controls/OrbitControls.js is not the shape sherd's "
        "viewer expects; use the three.js pinned in package-lock.json (run scripts/bootstrap.sh)",
        three.version));
  oc.replace(exp, 25, "THREE.OrbitControls = OrbitControls;");
  oc.replace(from, 15, "} = THREE;");
  oc.replace(imp, 8, "const {");
  out += "(function(){\n" + oc + "\n})();\n";
  // Nothing in it may close the inline <script>.
  for (auto at = out.find("</script"); at != std::string::npos; at = out.find("</script", at))
    out.replace(at, 8, "<\\/script");
  return out;
}

std::string base64(const std::string& bytes) {
  static const char* abc = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  std::size_t i = 0;
  auto at = [&](std::size_t k) {
    return static_cast<unsigned>(static_cast<unsigned char>(bytes[k]));
  };
  for (; i + 2 < bytes.size(); i += 3) {
    const unsigned v = (at(i) << 16) | (at(i + 1) << 8) | at(i + 2);
    out += {abc[(v >> 18) & 63], abc[(v >> 12) & 63], abc[(v >> 6) & 63], abc[v & 63]};
  }
  if (i + 1 == bytes.size()) {
    const unsigned v = at(i) << 16;
    out += {abc[(v >> 18) & 63], abc[(v >> 12) & 63], '=', '='};
  } else if (i + 2 == bytes.size()) {
    const unsigned v = (at(i) << 16) | (at(i + 1) << 8);
    out += {abc[(v >> 18) & 63], abc[(v >> 12) & 63], abc[(v >> 6) & 63], '='};
  }
  return out;
}

std::string viewer_html(const ViewerScene& scene, const std::string& glb,
                        const ThreeSources& three) {
  std::string page = viewer_page_template();
  const std::string title = xml_escape(scene.title);
  replace_once(page, "SHERD_TITLE", title);
  replace_once(page, "SHERD_TITLE", title);
  // Lines of 76 characters, so that editors and diff tools cope with the page.
  const std::string b64 = base64(glb);
  std::string wrapped;
  wrapped.reserve(b64.size() + b64.size() / 76 + 2);
  for (std::size_t i = 0; i < b64.size(); i += 76) wrapped += b64.substr(i, 76) + "\n";
  replace_once(page, "SHERD_GLB_BASE64", "\n" + wrapped);
  replace_once(page, "SHERD_THREE_JS",
               fmt::format("/* three {} */\n{}", three.version, three_classic_script(three)));
  return page;
}

}  // namespace sherd
