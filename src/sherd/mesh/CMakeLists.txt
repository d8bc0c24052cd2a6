sherd_stage(mesh
  SOURCES measure.cpp
  TESTS measure_test.cpp
  DEPS sherd_base)
