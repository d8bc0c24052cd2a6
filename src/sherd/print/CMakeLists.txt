# sherd_print: orient the printed parts, pack them on plates (3MF), slice them
# with PrusaSlicer and write the print plan (print.json, print.html).
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBZIP REQUIRED IMPORTED_TARGET libzip)

# The bundled profile goes into the binary, so sherd needs no source tree to find it.
set(profile ${PROJECT_SOURCE_DIR}/print-profiles/pla_fdm.ini)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${profile})
file(READ ${profile} SHERD_BUNDLED_PROFILE)
configure_file(bundled_profile.h.in ${CMAKE_CURRENT_BINARY_DIR}/generated/sherd/print/bundled_profile.h @ONLY)

sherd_stage(print
  SOURCES orient.cpp pack.cpp write_3mf.cpp slicer.cpp report.cpp print_options.cpp print_plan.cpp
  TESTS print_test.cpp
  DEPS sherd_base sherd_mesh sherd_render PkgConfig::LIBZIP Qhull::qhull_r nlohmann_json::nlohmann_json fmt::fmt)
target_include_directories(sherd_print PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
