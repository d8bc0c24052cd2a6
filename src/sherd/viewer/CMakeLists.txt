# sherd_viewer: the puzzle in 3D for people: puzzle.glb (assimp's glTF 2 exporter,
# meshes simplified by meshoptimizer) and viewer.html (three.js inlined, offline).
# The page is embedded at configure time, so an installed sherd needs no source tree.
set(viewer_page ${CMAKE_CURRENT_SOURCE_DIR}/viewer_page.html)
file(READ ${viewer_page} SHERD_VIEWER_PAGE)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${viewer_page})
configure_file(viewer_page.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/viewer_page.cpp @ONLY)

sherd_stage(viewer
  SOURCES scene.cpp write_glb.cpp viewer_html.cpp ${CMAKE_CURRENT_BINARY_DIR}/viewer_page.cpp
  TESTS viewer_test.cpp
  DEPS sherd_base sherd_mesh sherd_shell assimp::assimp nlohmann_json::nlohmann_json fmt::fmt)
