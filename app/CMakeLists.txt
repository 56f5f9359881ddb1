add_executable(mmrl main.cpp)
target_link_libraries(mmrl PRIVATE mmrl::bench_experiment mmrl::reports CLI11::CLI11 fmt::fmt mmrl_options mmrl_warnings)
set_target_properties(mmrl PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
