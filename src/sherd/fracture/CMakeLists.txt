sherd_stage(fracture
  SOURCES sphere.cpp
  TESTS sphere_test.cpp
  DEPS sherd_base nlohmann_json::nlohmann_json fmt::fmt Qhull::qhullcpp Qhull::qhull_r)
