find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)

# The randomised safety campaign (docs/robustness.md), a library so that tests can run one.
add_library(boomgov_campaign STATIC campaign/src/campaign.cpp)
add_library(boomgov::campaign ALIAS boomgov_campaign)
target_include_directories(boomgov_campaign PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/campaign/include)
target_link_libraries(boomgov_campaign PUBLIC boomgov::compiler boomgov::runtime Threads::Threads PRIVATE boomgov_warnings)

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
  boomgov/command_campaign.cpp
  boomgov/command_keygen.cpp
)
target_link_libraries(boomgov PRIVATE boomgov::compiler boomgov::runtime boomgov::report boomgov::planner boomgov::verify
  boomgov::campaign CLI11::CLI11 boomgov_warnings)
