#pragma once

#include <filesystem>
#include <optional>
#include <string>

#include "sherd/viewer/scene.h"

namespace sherd {

//! three.js as the viewer inlines it: the npm package's ES module build and
//! its OrbitControls, read from node_modules/three.
struct ThreeSources {
  std::string version;         //!< the package's version, e.g. "0.160.1"
  std::string module_js;       //!< build/three.module.min.js
  std::string orbit_controls;  //!< examples/jsm/controls/OrbitControls.js
};

//! node_modules/three under `root`; nullopt when it is not installed there.
std::optional<ThreeSources> read_three(const std::filesystem::path& root);

//! Where node_modules/three is: the first of sherd_roots() that holds it ($SHERD_ROOT,
//! else the nearest folder above the running program, the source tree for a build in
//! it, else share/sherd beside an installed bin/). Empty when none is.
std::filesystem::path find_three_root();

//! The two ES modules as one classic script that defines window.THREE (with
//! THREE.OrbitControls), so that the page runs from file:// where browsers
//! refuse to load modules. Throws Error when the files are not the shape
//! this expects (a three.js release that changed its build).
std::string three_classic_script(const ThreeSources& three);

//! viewer.html: one page that works offline, with the scene's GLB (`glb`, the
//! bytes of puzzle.glb) and three.js inlined.
std::string viewer_html(const ViewerScene& scene, const std::string& glb,
                        const ThreeSources& three);

//! Standard base64 (RFC 4648), as atob() reads it.
std::string base64(const std::string& bytes);

}  // namespace sherd
