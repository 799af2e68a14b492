cmake_minimum_required(VERSION 3.25)
project(boomgov VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(BOOMGOV_WERROR "Treat warnings as errors" OFF)
option(BOOMGOV_BUILD_TESTS "Build the tests" ON)
option(BOOMGOV_BUILD_BENCH "Build the Google Benchmark programs" ON)

# One warning set for every target of the project.
add_library(boomgov_warnings INTERFACE)
target_compile_options(boomgov_warnings INTERFACE -Wall -Wextra -Wpedantic
  $<$<BOOL:${BOOMGOV_WERROR}>:-Werror>)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)

add_subdirectory(runtime)     # Eigen + JSON only: what a crane controller links
add_subdirectory(tools/report) # SVG / HTML writers, no heavy dependencies
add_subdirectory(compiler)    # offline: yaml-cpp, CGAL
add_subdirectory(tools/planner) # OMPL comparison planner (offline)
add_subdirectory(tools/verify) # trajectory replay against the real geometry (Cartesian)
add_subdirectory(tools)       # the boomgov command

if(BOOMGOV_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(BOOMGOV_BUILD_BENCH)
  add_subdirectory(tools/bench)
endif()
