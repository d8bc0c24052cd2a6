# Google Benchmark programs (not tests): run with
#   fracture_bench --benchmark_repetitions=10 --benchmark_report_aggregates_only=true
add_executable(fracture_bench fracture_bench.cpp)
target_link_libraries(fracture_bench PRIVATE sherd_fracture benchmark::benchmark)
# Candidate search on the 60 k urn (plain program): search_bench [runs] [candidates] [voronoi|hierarchical]
add_executable(search_bench search_bench.cpp)
target_link_libraries(search_bench PRIVATE sherd_search sherd_puzzle sherd_mesh sherd_fracture)
