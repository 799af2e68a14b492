cmake_minimum_required(VERSION 3.25)
project(boomgov VERSION 0.1.0 LANGUAGES CXX C)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(BOOMGOV_WERROR "Treat warnings as errors" OFF)
option(BOOMGOV_BUILD_TESTS "Build the tests" ON)
option(BOOMGOV_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(BOOMGOV_SANITIZE "Build everything under AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(BOOMGOV_FUZZ "Build the libFuzzer targets of tests/fuzz (clang only)" OFF)

# Sanitizers apply to every target, the project's libraries included (tools/test --sanitize).
# UBSan's null, alignment and object-size checks are left to ASan, which catches the bad accesses
# they guard, and the reports need line tables only: the sanitized build took a third of CI's
# time, and these cut its heaviest translation units by a third (docs/robustness.md, "Sanitizers").
if(BOOMGOV_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize=null,alignment,object-size -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer)
  if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    add_compile_options(-gline-tables-only)  # after the build type's -g, so it wins
  endif()
  add_link_options(-fsanitize=address,undefined)
  add_compile_definitions(BOOMGOV_SANITIZED=1)  # tests may shrink their sizes (docs/robustness.md)
endif()
if(BOOMGOV_FUZZ AND NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "BOOMGOV_FUZZ needs clang (libFuzzer): configure with CXX=clang++")
endif()

# Static libraries end up in the Python module (a shared object) too: position-independent.
if(NOT BOOMGOV_SANITIZE AND NOT BOOMGOV_FUZZ)
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
endif()

# One warning set for every target of the project.
add_library(boomgov_warnings INTERFACE)
target_compile_options(boomgov_warnings INTERFACE -Wall -Wextra -Wpedantic
  $<$<BOOL:${BOOMGOV_WERROR}>:-Werror>)

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)

add_subdirectory(runtime)     # Eigen + JSON only: what a crane controller links
add_subdirectory(tools/report) # SVG / HTML writers, no heavy dependencies
add_subdirectory(compiler)    # offline: yaml-cpp, CGAL
add_subdirectory(tools/planner) # OMPL comparison planner (offline)
add_subdirectory(tools/verify) # trajectory replay against the real geometry (Cartesian)
add_subdirectory(tools)       # the boomgov command
add_subdirectory(tools/python) # the Python module (pybind11), when its packages are installed
add_subdirectory(tools/package) # install rules, the CMake package, the Debian package

# libFuzzer's coverage feedback only in the code the fuzz targets parse with (tests/fuzz): the
# readers and the artifact's validation. Everywhere else it would only slow the sanitized suite
# (about 2 x on Eigen code under ASan + UBSan; docs/robustness.md, "Sanitizers and fuzzing").
# libFuzzer itself is linked into the fuzz targets only (tests/fuzz/CMakeLists.txt).
if(BOOMGOV_FUZZ)
  set(fuzzed_sources
    runtime:src/artifact.cpp runtime:src/artifact_fields.cpp runtime:src/artifact_payload.cpp
    runtime:src/artifact_pitch_table.cpp runtime:src/artifact_validation.cpp runtime:src/signature.cpp
    runtime:src/load_case.cpp runtime:src/lyapunov_table.cpp runtime/simulation:src/compiled_site.cpp
    compiler:src/site_loader.cpp tools/report:src/trajectory_reader.cpp)
  foreach(entry IN LISTS fuzzed_sources)
    string(REPLACE ":" ";" parts "${entry}")
    list(GET parts 0 directory)
    list(GET parts 1 file)
    set_source_files_properties(${PROJECT_SOURCE_DIR}/${directory}/${file} DIRECTORY ${PROJECT_SOURCE_DIR}/${directory}
                                PROPERTIES COMPILE_OPTIONS -fsanitize=fuzzer-no-link)
  endforeach()
endif()

if(BOOMGOV_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(BOOMGOV_BUILD_BENCH)
  add_subdirectory(tools/bench)
endif()
