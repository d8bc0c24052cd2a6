# The orchestrator: configuration and the stages in order, for `sherd build`.
sherd_stage(pipeline
  SOURCES config.cpp
  TESTS config_test.cpp
  DEPS sherd_base nlohmann_json::nlohmann_json fmt::fmt)
