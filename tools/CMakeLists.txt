find_package(CLI11 REQUIRED)
add_executable(boomgov
  boomgov/main.cpp
  boomgov/artifact_source.cpp
  boomgov/command_compile.cpp
  boomgov/command_design.cpp
  boomgov/command_run.cpp
  boomgov/command_plan.cpp
  boomgov/command_compare.cpp
  boomgov/command_octomap.cpp
  boomgov/command_verify.cpp
)
target_link_libraries(boomgov PRIVATE boomgov::compiler boomgov::runtime boomgov::report boomgov::planner boomgov::verify
  CLI11::CLI11 boomgov_warnings)
