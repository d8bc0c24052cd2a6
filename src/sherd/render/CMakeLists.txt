# sherd_render: find an OpenSCAD engine and run render jobs (.scad → .stl) in parallel.
sherd_stage(render
  SOURCES process.cpp engine.cpp job_files.cpp progress.cpp stop_signals.cpp worker_pool.cpp driver.cpp
  TESTS engine_test.cpp driver_test.cpp
  DEPS sherd_base fmt::fmt nlohmann_json::nlohmann_json Threads::Threads)
