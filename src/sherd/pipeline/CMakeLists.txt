# The orchestrator: configuration, the plan, and the stages in order for `sherd build`.
sherd_stage(pipeline
  SOURCES config.cpp options.cpp run_lock.cpp last_good.cpp solidify.cpp search_stage.cpp auto_height.cpp pipeline.cpp verify_stage.cpp
          print_stage.cpp reprint_stage.cpp viewer_stage.cpp commands.cpp
  TESTS config_test.cpp magnet_render_test.cpp auto_height_test.cpp
  DEPS sherd_base sherd_fracture sherd_mesh sherd_shell sherd_puzzle sherd_search sherd_scad sherd_render sherd_verify
       sherd_report sherd_viewer sherd_print
       nlohmann_json::nlohmann_json fmt::fmt)

# sherd_core: the whole library, as the CLI and the tests link it.
add_library(sherd_core INTERFACE)
target_link_libraries(sherd_core INTERFACE sherd_pipeline)
