# boomgov::report: SVG plots and the HTML report (plain C++, no dependencies).
add_library(boomgov_report STATIC
  src/svg.cpp
  src/plot.cpp
  src/run_report.cpp
  src/embedding_view.cpp
  src/embedding_figure.cpp
  src/trajectory_reader.cpp
)
add_library(boomgov::report ALIAS boomgov_report)
target_include_directories(boomgov_report PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(boomgov_report PUBLIC boomgov::simulation PRIVATE boomgov_warnings)
