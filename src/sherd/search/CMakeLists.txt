#sherd_search : candidate patterns scored by the puzzle's metrics; the best that passes the gates.
sherd_stage(search SOURCES metrics.cpp search.cpp size_bound.cpp bed_height.cpp TESTS metrics_test.cpp size_bound_test.cpp bed_height_test.cpp DEPS sherd_puzzle
                sherd_fracture fmt::fmt Threads::Threads)
