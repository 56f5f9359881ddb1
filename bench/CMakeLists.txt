add_library(mmrl_bench STATIC)
add_library(mmrl::bench ALIAS mmrl_bench)
target_sources(mmrl_bench PRIVATE config_schema.cpp config_loader.cpp experiment_config.cpp progress.cpp
  batch_runner.cpp baseline_policy.cpp learning.cpp experiment.cpp)
target_include_directories(mmrl_bench PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mmrl_bench PUBLIC mmrl::sim TBB::tbb PRIVATE yaml-cpp fmt::fmt mmrl_options mmrl_warnings)
target_compile_definitions(mmrl_bench PRIVATE MMRL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
