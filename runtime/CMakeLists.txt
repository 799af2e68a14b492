# boomgov::runtime: loads a compiled artifact and governs the crane.
# Depends on Eigen and nlohmann_json, and privately on libsodium (artifact signatures, verified
# where the artifact is loaded: on the crane); no CGAL, OMPL, OctoMap, yaml-cpp.
add_library(boomgov_runtime STATIC
  src/artifact.cpp
  src/artifact_fields.cpp
  src/artifact_payload.cpp
  src/artifact_validation.cpp
  src/closed_loop.cpp
  src/constraint_set.cpp
  src/lyapunov_table.cpp
  src/tracking_bound.cpp
  src/artifact_pitch_table.cpp
  src/crane_model.cpp
  src/explicit_reference_governor.cpp
  src/predictive_margin.cpp
  src/files.cpp
  src/gain_schedule.cpp
  src/integrator.cpp
  src/load_case.cpp
  src/planned_path_governors.cpp
  src/reference_governor.cpp
  src/reference_clearance.cpp
  src/reference_path.cpp
  src/safety.cpp
  src/torque_constraints.cpp
  src/signature.cpp
)
add_library(boomgov::runtime ALIAS boomgov_runtime)
target_include_directories(boomgov_runtime PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
set_target_properties(boomgov_runtime PROPERTIES EXPORT_NAME runtime)
find_package(PkgConfig REQUIRED)
pkg_check_modules(SODIUM REQUIRED IMPORTED_TARGET libsodium)
target_link_libraries(boomgov_runtime PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE PkgConfig::SODIUM $<BUILD_INTERFACE:boomgov_warnings>)
install(TARGETS boomgov_runtime EXPORT boomgov-runtime-targets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
add_subdirectory(c)          # boomgov::c, the C API
add_subdirectory(simulation) # boomgov::simulation, the nonlinear crane simulated under the runtime
