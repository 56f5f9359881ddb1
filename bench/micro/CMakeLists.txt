find_package(benchmark REQUIRED)
add_executable(mmrl_bench_trials trial_bench.cpp)
target_link_libraries(mmrl_bench_trials PRIVATE mmrl::bench_experiment benchmark::benchmark mmrl_options)
