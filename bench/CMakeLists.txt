# The evaluation bench, one library per job:
#   config/      YAML into settings structs (the only user of yaml-cpp)
#   runner/      parallel batches over an index range, seeds, progress, hashes (the only user of TBB)
#   experiment/  the paper's pipeline: explore, fit, plan, evaluate; the agent registry; provenance; sweeps
#   store/       the results store, one SQLite file (the only user of SQLite); keeps the result records (common/records.h)
#   micro/       Google Benchmark suites
add_library(mmrl_bench_config STATIC)
add_library(mmrl::bench_config ALIAS mmrl_bench_config)
target_sources(mmrl_bench_config PRIVATE config/config_schema.cpp config/config_loader.cpp config/sweep_expression.cpp
  config/sweep.cpp config/mdp_manifest.cpp config/yaml_input.cpp)
target_include_directories(mmrl_bench_config PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mmrl_bench_config PUBLIC mmrl::common PRIVATE yaml-cpp fmt::fmt mmrl_options mmrl_warnings)

add_library(mmrl_bench_runner STATIC)
add_library(mmrl::bench_runner ALIAS mmrl_bench_runner)
target_sources(mmrl_bench_runner PRIVATE runner/progress.cpp runner/parallel_for.cpp runner/batch_runner.cpp runner/threads.cpp
  runner/tbb_executor.cpp)
target_include_directories(mmrl_bench_runner PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mmrl_bench_runner PUBLIC mmrl::sim PRIVATE TBB::tbb fmt::fmt mmrl_options mmrl_warnings)

add_library(mmrl_bench_experiment STATIC)
add_library(mmrl::bench_experiment ALIAS mmrl_bench_experiment)
target_sources(mmrl_bench_experiment PRIVATE experiment/experiment_config.cpp experiment/agent_registry.cpp
  experiment/resources.cpp experiment/provenance.cpp experiment/learning.cpp experiment/diagnostics.cpp experiment/stages.cpp
  experiment/sweep_runner.cpp experiment/sweep_run.cpp experiment/unit_queue.cpp experiment/planner_forms.cpp experiment/scaling_model.cpp experiment/sweep_spec.cpp experiment/experiment.cpp experiment/sequential.cpp experiment/ceiling.cpp experiment/ladder.cpp
  experiment/context_factors.cpp experiment/context/heading.cpp
  experiment/context/heading_change.cpp experiment/context/previous.cpp experiment/context/hold_age.cpp experiment/context/ball_move.cpp
  experiment/context/opponent_motion.cpp)
target_include_directories(mmrl_bench_experiment PUBLIC ${PROJECT_SOURCE_DIR}
  PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(mmrl_bench_experiment PUBLIC mmrl::bench_config mmrl::bench_runner
  PRIVATE fmt::fmt mmrl_options mmrl_warnings)

add_library(mmrl_bench_store STATIC)
add_library(mmrl::bench_store ALIAS mmrl_bench_store)
target_sources(mmrl_bench_store PRIVATE store/sqlite_db.cpp store/store_json.cpp store/result_store.cpp
  store/result_store_records.cpp store/result_store_read.cpp store/store_merge.cpp store/trial_sums.cpp store/table_sums.cpp
  store/store_tables.cpp)
target_include_directories(mmrl_bench_store PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mmrl_bench_store PUBLIC mmrl::common PRIVATE SQLite::SQLite3 fmt::fmt mmrl_options mmrl_warnings)

# The revision the binary is built from, regenerated at every build (cmake/revision.cmake).
add_custom_target(mmrl_revision
  COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR} -DVERSION=${PROJECT_VERSION} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/generated/mmrl_revision.h
          -P ${PROJECT_SOURCE_DIR}/cmake/revision.cmake
  BYPRODUCTS ${CMAKE_CURRENT_BINARY_DIR}/generated/mmrl_revision.h
  COMMENT "Recording the source revision")
add_dependencies(mmrl_bench_experiment mmrl_revision)

# The benchmark MDP interchange format (read by `mmrl plan`, written by `mmrl export-mdp`).
add_library(mmrl_bench_planner STATIC)
add_library(mmrl::bench_planner ALIAS mmrl_bench_planner)
target_sources(mmrl_bench_planner PRIVATE planner/mdp_files.cpp)
target_include_directories(mmrl_bench_planner PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mmrl_bench_planner PUBLIC mmrl::solver PRIVATE mmrl::bench_config fmt::fmt mmrl_options mmrl_warnings)

if(MMRL_BUILD_BENCH)
  add_subdirectory(micro)
endif()

# AI-Toolbox's value iteration as a measured peer of `mmrl plan` (scripts/planner_bench.sh
# --aitoolbox): configured only when MMRL_AITOOLBOX_DIR names a copy of AI-Toolbox's source (its
# include/ and src/), which never enters this repository, and built only when asked for by name
# (EXCLUDE_FROM_ALL: the suite's builds never compile it). The five AI-Toolbox sources its value
# iteration needs (sparse model, value iteration, MDP utilities, seeder, probability utilities)
# are compiled here with our flags, so both solvers get the same g++ and options.
set(MMRL_AITOOLBOX_DIR "" CACHE PATH "a copy of AI-Toolbox's source, for the planner benchmark's peer (empty: not built)")
if(MMRL_AITOOLBOX_DIR)
  set(aitoolbox_sources MDP/SparseModel.cpp MDP/Algorithms/ValueIteration.cpp MDP/Utils.cpp Seeder.cpp Utils/Probability.cpp)
  list(TRANSFORM aitoolbox_sources PREPEND "${MMRL_AITOOLBOX_DIR}/src/")
  foreach(f IN LISTS aitoolbox_sources)
    if(NOT EXISTS "${f}")
      message(FATAL_ERROR "MMRL_AITOOLBOX_DIR=${MMRL_AITOOLBOX_DIR}: ${f} is missing (expected AI-Toolbox's source tree)")
    endif()
  endforeach()
  add_executable(mmrl_aitoolbox_vi EXCLUDE_FROM_ALL planner/aitoolbox_vi.cpp ${aitoolbox_sources})
  target_include_directories(mmrl_aitoolbox_vi SYSTEM PRIVATE "${MMRL_AITOOLBOX_DIR}/include")
  target_link_libraries(mmrl_aitoolbox_vi PRIVATE mmrl::bench_planner fmt::fmt Boost::headers Eigen3::Eigen mmrl_options)
endif()
