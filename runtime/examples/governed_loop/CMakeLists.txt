# An out-of-tree consumer of an installed boomgov (docs/api.md): a crane controller's governed
# loop, in C++ against boomgov::runtime and in C against boomgov::c.
#   cmake -S runtime/examples/governed_loop -B build-example -DCMAKE_PREFIX_PATH=PREFIX
#   cmake --build build-example && build-example/governed_loop ARTIFACT.json 105 90 59 -48
cmake_minimum_required(VERSION 3.25)
project(governed_loop LANGUAGES C CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(boomgov 0.1 CONFIG REQUIRED)

add_executable(governed_loop governed_loop.cpp)
target_link_libraries(governed_loop PRIVATE boomgov::runtime)

add_executable(governed_loop_c governed_loop.c)
set_target_properties(governed_loop_c PROPERTIES C_STANDARD 99 LINKER_LANGUAGE CXX)
target_link_libraries(governed_loop_c PRIVATE boomgov::c boomgov::runtime m)

# What a controller links must stay free of the offline tools' dependencies (issue 16): walk
# boomgov::runtime's link interface, transitively, and refuse CGAL, OMPL, OctoMap and yaml-cpp.
function(boomgov_collect_links target out)
  set(seen ${${out}})
  get_target_property(links ${target} INTERFACE_LINK_LIBRARIES)
  if(NOT links)
    set(${out} ${seen} PARENT_SCOPE)
    return()
  endif()
  foreach(link IN LISTS links)
    string(REGEX REPLACE "^\\$<LINK_ONLY:(.*)>$" "\\1" link "${link}")
    if(link IN_LIST seen)
      continue()
    endif()
    list(APPEND seen ${link})
    if(TARGET ${link})
      boomgov_collect_links(${link} seen)
    endif()
  endforeach()
  set(${out} ${seen} PARENT_SCOPE)
endfunction()
set(runtime_links "")
boomgov_collect_links(boomgov::runtime runtime_links)
message(STATUS "boomgov::runtime links: ${runtime_links}")
foreach(link IN LISTS runtime_links)
  if(link MATCHES "[Cc][Gg][Aa][Ll]|[Oo][Mm][Pp][Ll]|[Oo]cto[Mm]ap|octomath|yaml")
    message(FATAL_ERROR "boomgov::runtime links ${link}: a crane controller must not need it")
  endif()
endforeach()
