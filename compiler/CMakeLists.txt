# boomgov::compiler: site description in, certified constraint artifact out.
find_package(yaml-cpp REQUIRED)
find_package(CGAL REQUIRED)
find_package(octomap REQUIRED)
# boomgov::design: the offline control design (Riccati, LQR and its schedule, the loop
# certificate, the Lyapunov LMI), Eigen only: its tests and `boomgov design` wait for no CGAL.
add_library(boomgov_design STATIC
  src/lqr.cpp
  src/loop_certificate.cpp
  src/loop_sweep.cpp
  src/lyapunov_design.cpp
  src/pitch_table.cpp
  src/maxdet_lmi.cpp
  src/riccati.cpp
)
add_library(boomgov::design ALIAS boomgov_design)
target_include_directories(boomgov_design PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
set_target_properties(boomgov_design PROPERTIES EXPORT_NAME design)
target_link_libraries(boomgov_design PUBLIC boomgov::runtime PRIVATE $<BUILD_INTERFACE:boomgov_warnings>)

add_library(boomgov_compiler STATIC
  src/compile_site.cpp
  src/site_loader.cpp
  src/site_setup.cpp
  src/load_cases.cpp
  src/swing_margin.cpp
  src/tightening.cpp
  src/obstacle_image.cpp
  src/image_columns.cpp
  src/image_outline.cpp
  src/convex_runs.cpp
  src/embedding_booleans.cpp
  src/embedding_excess.cpp
  src/tangent_embedding.cpp
  src/octree.cpp
)
add_library(boomgov::compiler ALIAS boomgov_compiler)
target_include_directories(boomgov_compiler PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
set_target_properties(boomgov_compiler PROPERTIES EXPORT_NAME compiler)
target_link_libraries(boomgov_compiler PUBLIC boomgov::design boomgov::simulation PRIVATE yaml-cpp CGAL::CGAL $<BUILD_INTERFACE:boomgov_warnings>)
# OctoMap only behind compiler/include/boomgov/compiler/octree.hpp (plain types).
target_include_directories(boomgov_compiler SYSTEM PRIVATE ${OCTOMAP_INCLUDE_DIRS})
target_link_libraries(boomgov_compiler PRIVATE ${OCTOMAP_LIBRARIES})

# UndefinedBehaviorSanitizer's vptr check trips inside CGAL 5.5's own headers: its arrangement
# iterators cast a face to the filtered iterator's value type (Arrangement_2_iterators.h:458,
# "downcast of address ... which does not point to an object of type"). That is CGAL's code, not
# ours; only the two CGAL translation units go without that one check (docs/robustness.md).
if(BOOMGOV_SANITIZE)
  set_source_files_properties(src/convex_runs.cpp src/embedding_booleans.cpp PROPERTIES COMPILE_OPTIONS -fno-sanitize=vptr)
endif()

# The design library and the compiler are installed for those who compile sites in-process
# (find_package(boomgov COMPONENTS compiler)); their headers are plain data, CGAL stays inside.
install(TARGETS boomgov_design boomgov_compiler EXPORT boomgov-compiler-targets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
