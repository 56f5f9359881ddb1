# Fuzz targets (libFuzzer's LLVMFuzzerTestOneInput), each with its own invariant beyond "no crash".
# In every build, <target>_replay runs the committed corpus (seeds and past crashes) as an
# ordinary test; with -DMMRL_FUZZ=ON (clang, scripts/fuzz.sh) fuzz_<target> is the libFuzzer
# binary itself.
set(MMRL_FUZZ_TARGETS config sweep_expression mdp_reader store_reader transition_stream record_wire)
set(fuzz_libs_config mmrl::bench_experiment)
set(fuzz_libs_transition_stream mmrl::core)
set(fuzz_libs_record_wire mmrl::bench_store)
# The wire encoding lives in the tool (app/); its fuzz target and seed maker compile it in.
set(fuzz_sources_record_wire ${PROJECT_SOURCE_DIR}/app/record_wire.cpp)
set(fuzz_libs_sweep_expression mmrl::bench_config)
set(fuzz_libs_mdp_reader mmrl::bench_planner)
set(fuzz_libs_store_reader mmrl::bench_store)

foreach(t IN LISTS MMRL_FUZZ_TARGETS)
  add_executable(fuzz_${t}_replay fuzz_${t}.cpp replay_main.cpp ${fuzz_sources_${t}})
  target_link_libraries(fuzz_${t}_replay PRIVATE ${fuzz_libs_${t}} mmrl_options)
  if(MMRL_FUZZ)
    add_executable(fuzz_${t} fuzz_${t}.cpp ${fuzz_sources_${t}})
    target_link_libraries(fuzz_${t} PRIVATE ${fuzz_libs_${t}} mmrl_options)
    target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
  endif()
endforeach()

add_test(NAME Fuzz.ConfigCorpusReplays COMMAND fuzz_config_replay ${PROJECT_SOURCE_DIR}/configs
         ${CMAKE_CURRENT_SOURCE_DIR}/corpus/config ${CMAKE_CURRENT_SOURCE_DIR}/crashes/config)
add_test(NAME Fuzz.SweepExpressionCorpusReplays COMMAND fuzz_sweep_expression_replay
         ${CMAKE_CURRENT_SOURCE_DIR}/corpus/sweep_expression ${CMAKE_CURRENT_SOURCE_DIR}/crashes/sweep_expression)
add_test(NAME Fuzz.MdpReaderCorpusReplays COMMAND fuzz_mdp_reader_replay
         ${CMAKE_CURRENT_SOURCE_DIR}/corpus/mdp_reader ${CMAKE_CURRENT_SOURCE_DIR}/crashes/mdp_reader)
add_test(NAME Fuzz.StoreReaderCorpusReplays
  COMMAND sh -c "'${CMAKE_CURRENT_SOURCE_DIR}/make_store_seed.sh' '$<TARGET_FILE:mmrl>' '${PROJECT_SOURCE_DIR}' '${CMAKE_CURRENT_BINARY_DIR}/store_seed' && '$<TARGET_FILE:fuzz_store_reader_replay>' '${CMAKE_CURRENT_BINARY_DIR}/store_seed' '${CMAKE_CURRENT_SOURCE_DIR}/crashes/store_reader'")
set_tests_properties(Fuzz.StoreReaderCorpusReplays PROPERTIES TIMEOUT 300)
add_test(NAME Fuzz.TransitionStreamCorpusReplays COMMAND fuzz_transition_stream_replay
         ${CMAKE_CURRENT_SOURCE_DIR}/corpus/transition_stream ${CMAKE_CURRENT_SOURCE_DIR}/crashes/transition_stream)
add_executable(make_wire_seed make_wire_seed.cpp ${fuzz_sources_record_wire})
target_link_libraries(make_wire_seed PRIVATE ${fuzz_libs_record_wire} mmrl_options)
add_test(NAME Fuzz.RecordWireCorpusReplays
  COMMAND sh -c "'$<TARGET_FILE:make_wire_seed>' '${CMAKE_CURRENT_BINARY_DIR}/wire_seed' && '$<TARGET_FILE:fuzz_record_wire_replay>' '${CMAKE_CURRENT_BINARY_DIR}/wire_seed' '${CMAKE_CURRENT_SOURCE_DIR}/crashes/record_wire'")
