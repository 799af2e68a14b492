find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)

# The randomised safety campaign (docs/robustness.md), a library so that tests can run one.
add_library(boomgov_campaign STATIC campaign/src/campaign.cpp campaign/src/campaign_assist.cpp campaign/src/campaign_shards.cpp
  campaign/src/confidence.cpp)
add_library(boomgov::campaign ALIAS boomgov_campaign)
target_include_directories(boomgov_campaign PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/campaign/include)
# The planner for --governor assisted (campaign_assist.hpp).
target_link_libraries(boomgov_campaign PUBLIC boomgov::compiler boomgov::runtime Threads::Threads PRIVATE boomgov::planner boomgov_warnings)
# Campaigns over MPI ranks where MPI is installed (tools/deps installs OpenMPI). Not in the
# sanitized build: its MPI test runs in the Release suite only (tests/CMakeLists.txt).
if(NOT BOOMGOV_SANITIZE)
  find_package(MPI COMPONENTS CXX QUIET)
endif()
if(MPI_CXX_FOUND)
  add_library(boomgov_campaign_mpi STATIC campaign/src/campaign_mpi.cpp)
  add_library(boomgov::campaign_mpi ALIAS boomgov_campaign_mpi)
  target_link_libraries(boomgov_campaign_mpi PUBLIC boomgov::campaign PRIVATE MPI::MPI_CXX boomgov_warnings)
endif()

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
target_link_libraries(boomgov PRIVATE boomgov::compiler boomgov::runtime boomgov::report boomgov::planner boomgov::verify_files
  boomgov::campaign CLI11::CLI11 boomgov_warnings)
if(MPI_CXX_FOUND)
  target_link_libraries(boomgov PRIVATE boomgov::campaign_mpi)
  target_compile_definitions(boomgov PRIVATE BOOMGOV_HAVE_MPI=1)
endif()
install(TARGETS boomgov RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
