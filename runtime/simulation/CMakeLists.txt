# boomgov::simulation: the nonlinear crane under the inner loop and a governor, with wind and
# measurement noise, run on a compiled site's scenarios. Beside the runtime, not in it: a crane
# controller links boomgov::runtime only.
add_library(boomgov_simulation STATIC
  src/compiled_site.cpp
  src/disturbance.cpp
  src/simulator.cpp
)
add_library(boomgov::simulation ALIAS boomgov_simulation)
target_include_directories(boomgov_simulation PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
set_target_properties(boomgov_simulation PROPERTIES EXPORT_NAME simulation)
target_link_libraries(boomgov_simulation PUBLIC boomgov::runtime PRIVATE $<BUILD_INTERFACE:boomgov_warnings>)
install(TARGETS boomgov_simulation EXPORT boomgov-runtime-targets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
