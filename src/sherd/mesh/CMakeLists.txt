sherd_stage(mesh
  SOURCES measure.cpp weld.cpp read_mesh.cpp read_points.cpp topology.cpp frame.cpp raycast.cpp urn.cpp winding.cpp winding_band.cpp clip.cpp bed_fit.cpp
  TESTS measure_test.cpp mesh_io_test.cpp topology_test.cpp frame_test.cpp urn_test.cpp raycast_test.cpp winding_test.cpp bed_fit_test.cpp
  DEPS sherd_base assimp::assimp Qhull::qhull_r nlohmann_json::nlohmann_json fmt::fmt)
