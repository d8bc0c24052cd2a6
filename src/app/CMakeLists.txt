add_executable(sherd main.cpp)
target_link_libraries(sherd PRIVATE sherd_core CLI11::CLI11 sherd_warnings)
target_compile_definitions(sherd PRIVATE SHERD_VERSION="${PROJECT_VERSION}")
