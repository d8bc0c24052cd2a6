sherd_stage(puzzle
  SOURCES chunks.cpp sector.cpp cap_triangulation.cpp magnets.cpp magnet_check.cpp base.cpp engrave.cpp assembly_svg.cpp magnet_plan.cpp metrics.cpp search.cpp contact_sheet.cpp
  TESTS chunks_test.cpp sector_test.cpp magnets_test.cpp base_test.cpp engrave_test.cpp assembly_test.cpp metrics_test.cpp search_test.cpp
  DEPS sherd_base sherd_mesh sherd_fracture nlohmann_json::nlohmann_json fmt::fmt Threads::Threads)
