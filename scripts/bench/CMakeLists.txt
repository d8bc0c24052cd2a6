# The benches read the bundled urn from the source tree (programs, not the library).
add_compile_definitions(SHERD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Google Benchmark programs (not tests): run with
#   fracture_bench --benchmark_repetitions=10 --benchmark_report_aggregates_only=true
add_executable(fracture_bench fracture_bench.cpp)
target_link_libraries(fracture_bench PRIVATE sherd_fracture benchmark::benchmark)
# Candidate search on the 60 k urn (plain program): search_bench [runs] [candidates] [voronoi|hierarchical]
add_executable(search_bench search_bench.cpp)
target_link_libraries(search_bench PRIVATE sherd_search sherd_puzzle sherd_mesh sherd_fracture)
# Shell offset on the urn (plain program): sherd_shell_bench [triangles] [voxel]; see shell_bench.sh.
add_executable(sherd_shell_bench shell_bench.cpp)
target_include_directories(sherd_shell_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(sherd_shell_bench PRIVATE sherd_shell sherd_warnings)
# Distance between two surfaces (plain program): sherd_mesh_distance A.stl B.stl
add_executable(sherd_mesh_distance mesh_distance.cpp)
target_link_libraries(sherd_mesh_distance PRIVATE sherd_mesh sherd_warnings)
# The search's exact check on a prepared shell (plain program): check_bench SHELL.stl [pieces] [checks]
add_executable(check_bench check_bench.cpp)
target_link_libraries(check_bench PRIVATE sherd_search sherd_mesh sherd_fracture sherd_warnings)
