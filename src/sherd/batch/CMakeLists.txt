# sherd_batch: a collection of scans (and variants) as puzzles, run here or as a Slurm job
# array, with one index of the results (sherd batch).
sherd_stage(batch
  SOURCES collection.cpp run_puzzle.cpp index.cpp slurm.cpp batch.cpp
  TESTS batch_test.cpp
  DEPS sherd_pipeline sherd_render sherd_scad sherd_base nlohmann_json::nlohmann_json fmt::fmt)
# The CLI and the tests link the whole library through sherd_core.
target_link_libraries(sherd_core INTERFACE sherd_batch)
