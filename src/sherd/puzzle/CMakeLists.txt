sherd_stage(puzzle
  SOURCES chunks.cpp handover.cpp sector.cpp cap_triangulation.cpp magnets.cpp base.cpp engrave.cpp magnet_plan.cpp plan.cpp
  TESTS chunks_test.cpp handover_test.cpp sector_test.cpp base_test.cpp engrave_test.cpp
  DEPS sherd_base sherd_mesh sherd_fracture nlohmann_json::nlohmann_json fmt::fmt Threads::Threads)
