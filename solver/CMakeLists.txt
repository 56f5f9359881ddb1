add_library(mmrl_solver STATIC)
add_library(mmrl::solver ALIAS mmrl_solver)
target_sources(mmrl_solver PRIVATE sparse_mdp.cpp value_iteration.cpp factored_mdp.cpp dense_kernel.cpp cholmod_mdp.cpp policy_iteration.cpp dense_reference.cpp held_actions.cpp)
# The sparse kernel's four-double vectors only pass between always-inlined helpers, so GCC's note
# that their ABI differs without AVX (-Wpsabi) is moot.
set_source_files_properties(factored_mdp.cpp dense_kernel.cpp PROPERTIES COMPILE_OPTIONS -Wno-psabi)
target_include_directories(mmrl_solver PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mmrl_solver PUBLIC mmrl::common SuiteSparse::CHOLMOD Eigen3::Eigen PRIVATE SuiteSparse::UMFPACK mmrl_options mmrl_warnings)
