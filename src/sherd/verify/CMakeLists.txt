sherd_stage(verify
  SOURCES verify.cpp magnet_check.cpp puzzle_check.cpp
  TESTS verify_test.cpp magnets_test.cpp
  DEPS sherd_mesh sherd_fracture sherd_puzzle sherd_search fmt::fmt nlohmann_json::nlohmann_json)
