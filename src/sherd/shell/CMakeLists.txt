# shell: solid, shell and core from a raw scan (OpenVDB level sets), scan
# repairs, preview LOD (meshoptimizer) and the .scad of shell, core, sections.
#
# OpenVDB: Debian's FindOpenVDB.cmake insists on the boost_iostreams CMake
# package (libboost-iostreams-dev), which only its delayed file loading needs;
# sherd reads no .vdb files, so the library is imported directly.
find_package(TBB REQUIRED CONFIG)
find_package(Imath REQUIRED CONFIG)
find_package(meshoptimizer REQUIRED)
if(NOT TARGET OpenVDB::openvdb)
  find_library(SHERD_OPENVDB_LIBRARY NAMES openvdb REQUIRED)
  find_path(SHERD_OPENVDB_INCLUDE openvdb/openvdb.h REQUIRED)
  add_library(OpenVDB::openvdb SHARED IMPORTED)
  set_target_properties(OpenVDB::openvdb PROPERTIES
    IMPORTED_LOCATION ${SHERD_OPENVDB_LIBRARY}
    INTERFACE_INCLUDE_DIRECTORIES ${SHERD_OPENVDB_INCLUDE}
    INTERFACE_LINK_LIBRARIES "TBB::tbb;Imath::Imath")
endif()

# The library template is embedded at configure time, like scad/puzzle.scad.
# OpenVDB is linked into a module of its own, which offset.cpp loads with
# dlopen on first use (vdb_module.h): linked into sherd, its relocations cost
# every sherd command about 60 ms at start, solidify or not.
add_library(sherd_vdb MODULE vdb_module.cpp)
target_include_directories(sherd_vdb PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(sherd_vdb PRIVATE OpenVDB::openvdb TBB::tbb sherd_warnings)

sherd_stage(shell
  SOURCES offset.cpp shell.cpp star_core.cpp radial_offset.cpp star_shell.cpp core_layout.cpp repair.cpp self_intersection.cpp lod.cpp
    decimate.cpp points_surface.cpp open_points_surface.cpp closed_points_surface.cpp
    wrapped_points_surface.cpp loop_subdivision.cpp thin_vessel.cpp closed_kind.cpp
  TESTS shell_test.cpp thin_vessel_test.cpp closed_kind_test.cpp star_core_test.cpp radial_offset_test.cpp repair_test.cpp lod_test.cpp decimate_test.cpp points_surface_test.cpp open_points_surface_test.cpp closed_points_surface_test.cpp
    wrapped_points_surface_test.cpp
  DEPS sherd_mesh meshoptimizer::meshoptimizer fmt::fmt ${CMAKE_DL_LIBS})
# CGAL (header-only, Debian libcgal-dev): the advancing front that meshes a partial view of
# points (open_points_surface.cpp); private, so its flags stay in this library.
find_package(CGAL REQUIRED)
target_link_libraries(sherd_shell PRIVATE CGAL::CGAL)
target_compile_definitions(sherd_shell PRIVATE SHERD_VDB_MODULE_PATH="$<TARGET_FILE:sherd_vdb>")
add_dependencies(sherd_shell sherd_vdb)

# Times make_shell_surfaces on a 1.3 M-triangle urn wall (scripts/bench/shell_bench.sh);
# it borrows the test fixtures' surface of revolution.