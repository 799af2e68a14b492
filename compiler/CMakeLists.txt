# boomgov::compiler: site description in, certified constraint artifact out.
find_package(yaml-cpp REQUIRED)
find_package(CGAL REQUIRED)
find_package(octomap REQUIRED)
add_library(boomgov_compiler STATIC
  src/compile_site.cpp
  src/lyapunov_design.cpp
  src/maxdet_lmi.cpp
  src/site_loader.cpp
  src/site_setup.cpp
  src/swing_margin.cpp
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
target_include_directories(boomgov_compiler PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(boomgov_compiler PUBLIC boomgov::runtime PRIVATE yaml-cpp CGAL::CGAL boomgov_warnings)
# OctoMap only behind compiler/include/boomgov/compiler/octree.hpp (plain types).
target_include_directories(boomgov_compiler SYSTEM PRIVATE ${OCTOMAP_INCLUDE_DIRS})
target_link_libraries(boomgov_compiler PRIVATE ${OCTOMAP_LIBRARIES})
