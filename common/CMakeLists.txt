# The bottom layer: settings declared once (params.h) and invariant checks (check.h). Includes
# nothing of ours; every other library may include it.
add_library(mmrl_common STATIC)
add_library(mmrl::common ALIAS mmrl_common)
target_sources(mmrl_common PRIVATE params.cpp)
target_include_directories(mmrl_common PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mmrl_common PRIVATE fmt::fmt mmrl_options mmrl_warnings)
