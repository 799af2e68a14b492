# boomgov::planner: the OMPL comparison planner, plan execution and the comparison with the ERG.
# OMPL's CMake config has no imported target (docs: ../shared/notes/toolchain.md).
find_package(ompl REQUIRED)
add_library(boomgov_planner STATIC
  src/joint_space_map.cpp
  src/path_planner.cpp
  src/plan_execution.cpp
  src/comparison.cpp
  src/plan_report.cpp
)
add_library(boomgov::planner ALIAS boomgov_planner)
target_include_directories(boomgov_planner PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_include_directories(boomgov_planner SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
target_link_libraries(boomgov_planner PUBLIC boomgov::runtime boomgov::simulation boomgov::compiler boomgov::report PRIVATE boomgov::verify ${OMPL_LIBRARIES} boomgov_warnings)
