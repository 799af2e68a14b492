# boomgov::verify: trajectory replay against the original geometry (Cartesian; docs/verify.md).
# Deliberately not linked to boomgov::compiler: the octree and site readers are used by the CLI,
# which hands plain boxes in.
add_library(boomgov_verify STATIC src/verify.cpp)
add_library(boomgov::verify ALIAS boomgov_verify)
target_include_directories(boomgov_verify PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(boomgov_verify PUBLIC boomgov::report boomgov::runtime PRIVATE nlohmann_json::nlohmann_json boomgov_warnings)

# boomgov::verify_files: the command from its files (site, octree, trajectory.csv), shared by the
# CLI and the Python module; the one part that reads with the compiler's loaders.
add_library(boomgov_verify_files STATIC src/verify_files.cpp)
add_library(boomgov::verify_files ALIAS boomgov_verify_files)
target_link_libraries(boomgov_verify_files PUBLIC boomgov::verify boomgov::compiler PRIVATE boomgov_warnings)
