# The library template is embedded at configure time, so an installed sherd
# needs no source tree to write scad/puzzle.scad.
set(puzzle_scad ${CMAKE_CURRENT_SOURCE_DIR}/../../../scad-templates/puzzle.scad)
file(READ ${puzzle_scad} SHERD_PUZZLE_SCAD)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${puzzle_scad})
configure_file(puzzle_library.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/puzzle_library.cpp @ONLY)
set(shell_scad_template ${CMAKE_CURRENT_SOURCE_DIR}/../../../scad-templates/shell.scad)
file(READ ${shell_scad_template} SHERD_SHELL_SCAD)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${shell_scad_template})
configure_file(shell_library.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/shell_library.cpp @ONLY)

sherd_stage(scad
  SOURCES emit.cpp escape.cpp literals.cpp makefile.cpp shell_scad.cpp
          ${CMAKE_CURRENT_BINARY_DIR}/puzzle_library.cpp ${CMAKE_CURRENT_BINARY_DIR}/shell_library.cpp
  TESTS escape_test.cpp scad_emit_test.cpp core_test.cpp core_magnets_test.cpp
  DEPS sherd_base sherd_shell sherd_puzzle fmt::fmt)
