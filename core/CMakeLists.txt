add_library(mmrl_core STATIC)
add_library(mmrl::core ALIAS mmrl_core)
target_sources(mmrl_core PRIVATE action_set.cpp baseline_agents.cpp context.cpp context/heading.cpp experience.cpp self_assignment.cpp sticky_hmm.cpp transition_stream.cpp filter_gate.cpp forward_model.cpp hmm_gate.cpp
  gate.cpp gate_registry.cpp identifiability.cpp learned_agents.cpp likelihood_gate.cpp log_window.cpp mirror_greedy.cpp module_map.cpp shuffled_agent.cpp)
target_include_directories(mmrl_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mmrl_core PUBLIC mmrl::solver mmrl::common Eigen3::Eigen PRIVATE fmt::fmt mmrl_options mmrl_warnings)
