sherd_stage(puzzle
  SOURCES sector.cpp cap_triangulation.cpp
  TESTS sector_test.cpp
  DEPS sherd_base sherd_mesh sherd_fracture)
