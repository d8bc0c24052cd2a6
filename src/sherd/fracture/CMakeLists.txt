sherd_stage(fracture
  SOURCES sphere.cpp voronoi.cpp pattern_io.cpp spherical_polygon.cpp fractal_curve.cpp hierarchical.cpp
  TESTS sphere_test.cpp voronoi_test.cpp pattern_io_test.cpp spherical_polygon_test.cpp hierarchical_test.cpp
  DEPS sherd_base nlohmann_json::nlohmann_json fmt::fmt Qhull::qhullcpp Qhull::qhull_r)
