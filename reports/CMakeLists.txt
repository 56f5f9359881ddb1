# Statistics, tables and figures over plain result records (records.h); knows nothing of how the
# results were made, so it links nothing of ours but common/.
add_library(mmrl_reports STATIC)
add_library(mmrl::reports ALIAS mmrl_reports)
target_sources(mmrl_reports PRIVATE stats.cpp barnard.cpp power.cpp summary.cpp atomic_file.cpp subprocess.cpp report_data.cpp
  report_markdown.cpp self_assignment_report.cpp markdown_html.cpp report_writer.cpp sweep_summary.cpp sweep_report.cpp output_folder.cpp)
target_include_directories(mmrl_reports PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mmrl_reports PUBLIC mmrl::common Boost::headers PRIVATE fmt::fmt mmrl_options mmrl_warnings)
target_compile_definitions(mmrl_reports PRIVATE MMRL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
