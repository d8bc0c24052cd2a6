sherd_stage(verify
  SOURCES verify.cpp
  TESTS verify_test.cpp
  DEPS sherd_mesh fmt::fmt nlohmann_json::nlohmann_json)
