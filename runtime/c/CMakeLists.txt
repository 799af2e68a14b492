# boomgov::c: the C API (include/boomgov/boomgov.h) over the runtime, for C controllers and FFIs.
add_library(boomgov_c STATIC src/boomgov_c.cpp)
add_library(boomgov::c ALIAS boomgov_c)
target_include_directories(boomgov_c PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(boomgov_c PRIVATE boomgov::runtime $<BUILD_INTERFACE:boomgov_warnings>)
target_compile_definitions(boomgov_c PRIVATE BOOMGOV_VERSION_STRING="${PROJECT_VERSION}")
# Position-independent: the Python module links it into a shared object.
set_target_properties(boomgov_c PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME c)
install(TARGETS boomgov_c EXPORT boomgov-runtime-targets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
