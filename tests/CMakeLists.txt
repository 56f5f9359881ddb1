find_package(GTest REQUIRED)
include(GoogleTest)

add_library(mmrl_test_support STATIC support/scenarios.cpp)
target_include_directories(mmrl_test_support PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mmrl_test_support PUBLIC mmrl::sim GTest::gtest PRIVATE mmrl_options)

add_executable(mmrl_tests
  layering_test.cpp
  common/params_test.cpp
  core/forward_model_test.cpp
  core/context_test.cpp
  core/heading_factor_test.cpp
  core/gate_test.cpp
  core/log_window_test.cpp
  core/likelihood_gate_test.cpp
  core/filter_gate_test.cpp
  core/hmm_gate_test.cpp
  core/self_assignment_test.cpp
  core/decision_steps_test.cpp
  core/decision_clock_test.cpp
  core/identifiability_test.cpp
  core/learned_agents_test.cpp
  core/mirror_greedy_test.cpp
  solver/value_iteration_test.cpp
  solver/sparse_mdp_test.cpp
  solver/cholmod_view_test.cpp
  solver/factored_mdp_test.cpp
  solver/dense_kernel_test.cpp
  solver/held_actions_test.cpp
  reports/stats_test.cpp
  reports/record_csv_test.cpp
  reports/barnard_test.cpp
  reports/power_test.cpp
  reports/end_to_end_test.cpp
  sim/omni_camera_test.cpp
  sim/soccer_world_test.cpp
  sim/trial_test.cpp
  sim/world_test.cpp
  sim/golden_test.cpp
  sim/mirror_test.cpp
  sim/box2d_timer_test.cpp
  reports/atomic_file_test.cpp
  reports/output_folder_test.cpp
  reports/subprocess_test.cpp
  reports/browser_test.cpp
  reports/summary_test.cpp
  bench/runner/batch_runner_test.cpp
  bench/runner/parallel_for_test.cpp
  bench/runner/progress_test.cpp
  bench/runner/tbb_executor_test.cpp
  bench/config/config_loader_test.cpp
  bench/config/sweep_test.cpp
  bench/experiment/sweep_spec_test.cpp
  bench/experiment/physical_ranges_test.cpp
  bench/experiment/agent_registry_test.cpp
  bench/planner/mdp_files_test.cpp
  bench/experiment/diagnostics_test.cpp
  bench/experiment/sweep_runner_test.cpp
  bench/experiment/sequential_test.cpp
  bench/experiment/positive_control_test.cpp
  bench/experiment/self_assignment_pipeline_test.cpp
  bench/experiment/heading_pipeline_test.cpp
  bench/experiment/decisions_pipeline_test.cpp
  bench/experiment/exploration_spec_test.cpp
  bench/experiment/golden_learned_test.cpp
  bench/experiment/context_factor_test.cpp
  bench/experiment/ceiling_test.cpp
  bench/experiment/ladder_test.cpp
  bench/experiment/field_control_test.cpp
  bench/experiment/scaling_model_test.cpp
  bench/experiment/unit_queue_test.cpp
  bench/store/result_store_test.cpp
  bench/store/result_store_integrity_test.cpp
  bench/store/record_table_test.cpp
  bench/experiment/planner_forms_test.cpp
  bench/experiment/warm_start_test.cpp
  app/power_command_test.cpp
  app/sweep_resume_test.cpp
  app/store_sink_test.cpp
  app/identifiability_command_test.cpp
  app/ladder_command_test.cpp
  app/record_wire_test.cpp
  app/schema_command_test.cpp
  ../app/schema_command.cpp
  ../app/run_record.cpp
  ../app/record_store.cpp
  ../app/record_wire.cpp
  ../app/store_sink.cpp
  ../app/store_commands.cpp
  ../app/declared_plan.cpp
  ../app/power_command.cpp
)
target_link_libraries(mmrl_tests PRIVATE mmrl_test_support mmrl::bench_experiment mmrl::bench_planner mmrl::bench_store mmrl::reports yaml-cpp fmt::fmt
  CLI11::CLI11 GTest::gtest_main mmrl_options)
target_compile_definitions(mmrl_tests PRIVATE MMRL_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  MMRL_BINARY_DIR="${PROJECT_BINARY_DIR}")
gtest_discover_tests(mmrl_tests DISCOVERY_TIMEOUT 60)
# Tests that run the tool itself need it built; the tsan preset runs none of them and builds
# mmrl_tests alone (CMakePresets.json), which saves compiling the tool under ThreadSanitizer.
if(NOT MMRL_SANITIZE STREQUAL "thread")
  add_dependencies(mmrl_tests mmrl)
endif()

# Scale-out, through the real tool: job-array shards and `mmrl merge` (always), and the real
# mpirun (when built with MPI; Debian's openmpi-bin, installed by scripts/setup.sh).
find_program(MMRL_SQLITE3 sqlite3 REQUIRED)
add_test(NAME Docs.QuickExamplesRunAsWritten
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/docs_commands_test.sh $<TARGET_FILE:mmrl> ${PROJECT_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/docs_commands_work)
set_tests_properties(Docs.QuickExamplesRunAsWritten PROPERTIES TIMEOUT 600)
# The Python readers take record fields from the tool's own schema (reports/mmrl_schema.py).
add_test(NAME Schema.PythonReadersReadTheToolsSchema
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/schema_python_test.sh $<TARGET_FILE:mmrl> ${PROJECT_SOURCE_DIR})
# docs/extending.md's gate recipe built as written against this build's core library (not under the
# sanitizers, whose libraries need their runtime linked in).
if(NOT MMRL_SANITIZE)
  add_test(NAME Recipes.AGateFromTheRecipeBuildsRegistersAndRuns
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/recipe_gate_test.sh ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/recipe_gate_work
            ${CMAKE_CXX_COMPILER} $<TARGET_FILE:mmrl_core> $<TARGET_FILE:mmrl_solver> $<TARGET_FILE:mmrl_common>)
  set_tests_properties(Recipes.AGateFromTheRecipeBuildsRegistersAndRuns PROPERTIES TIMEOUT 300)
endif()
add_test(NAME Trust.CrashesAtEveryWriteBoundaryResumeToTheSameRows
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/app/fault_injection_test.sh $<TARGET_FILE:mmrl> ${PROJECT_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/fault_injection_work)
set_tests_properties(Trust.CrashesAtEveryWriteBoundaryResumeToTheSameRows PROPERTIES TIMEOUT 900)
# The read-only fault (LD_PRELOAD; not in sanitizer builds, whose runtime must load first).
add_library(mmrl_test_erofs_shim MODULE app/erofs_shim.cpp)
add_test(NAME Trust.ReadOnlyStoreMidSweepResumesToTheSameRows
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/app/read_only_store_test.sh $<TARGET_FILE:mmrl> ${PROJECT_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/read_only_work $<TARGET_FILE:mmrl_test_erofs_shim>)
set_tests_properties(Trust.ReadOnlyStoreMidSweepResumesToTheSameRows PROPERTIES TIMEOUT 600)
# The hostile-input probes, as data (tests/app/probes/probes.py): each a command, its exit code,
# its message and the files it must leave alone. A new feature adds its rows there.
add_test(NAME Trust.HostileProbesAreRefusedAsDeclared
  COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/app/probes/run_probes.py $<TARGET_FILE:mmrl> ${PROJECT_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/probe_work)
# MMRL_PROBES_MPI: whether this mmrl was built with MPI (the sanitizer presets build without it).
if(MMRL_WITH_MPI)
  set(MMRL_PROBES_MPI 1)
else()
  set(MMRL_PROBES_MPI 0)
endif()
set_tests_properties(Trust.HostileProbesAreRefusedAsDeclared PROPERTIES TIMEOUT 300
  ENVIRONMENT "MMRL_PROBES_MPI=${MMRL_PROBES_MPI}")
add_test(NAME ScaleOut.ShardsMergeIntoTheUnshardedRows
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/app/shard_merge_test.sh $<TARGET_FILE:mmrl> ${PROJECT_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/shard_merge_work)
set_tests_properties(ScaleOut.ShardsMergeIntoTheUnshardedRows PROPERTIES TIMEOUT 600)
if(MMRL_WITH_MPI)
  find_program(MMRL_MPIRUN NAMES mpirun REQUIRED HINTS ${MPIEXEC_EXECUTABLE})
  add_test(NAME ScaleOut.MpiRanksStoreTheSameRowsAndSurviveAKilledRank
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/app/mpi/mpi_test.sh $<TARGET_FILE:mmrl> ${PROJECT_SOURCE_DIR}
            ${CMAKE_CURRENT_BINARY_DIR}/mpi_work)
  set_tests_properties(ScaleOut.MpiRanksStoreTheSameRowsAndSurviveAKilledRank PROPERTIES TIMEOUT 900 RUN_SERIAL TRUE)
endif()

add_subdirectory(fuzz)
