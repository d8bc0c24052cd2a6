sherd_stage(verify
  SOURCES verify.cpp
  TESTS verify_test.cpp
  DEPS sherd_mesh sherd_fracture fmt::fmt nlohmann_json::nlohmann_json)
