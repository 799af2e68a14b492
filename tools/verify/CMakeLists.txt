# boomgov::verify: trajectory replay against the original geometry (Cartesian; docs/verify.md).
# Deliberately not linked to boomgov::compiler: the octree and site readers are used by the CLI,
# which hands plain boxes in.
add_library(boomgov_verify STATIC src/verify.cpp)
add_library(boomgov::verify ALIAS boomgov_verify)
target_include_directories(boomgov_verify PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(boomgov_verify PUBLIC boomgov::report boomgov::runtime PRIVATE nlohmann_json::nlohmann_json boomgov_warnings)
