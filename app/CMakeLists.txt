# The mmrl tool: the only target that knows every library (and the only user of CLI11).
add_executable(mmrl main.cpp run_record.cpp store_sink.cpp store_commands.cpp sweep_command.cpp plan_command.cpp power_command.cpp identifiability_command.cpp)
target_include_directories(mmrl PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(mmrl PRIVATE mmrl::bench_experiment mmrl::bench_planner mmrl::bench_store mmrl::reports CLI11::CLI11 fmt::fmt mmrl_options mmrl_warnings)
set_target_properties(mmrl PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
