# Installation (cmake --install build --prefix P) and the Debian package (cpack -G DEB):
# headers, static libraries, the boomgov command, the Python module and the CMake package
# boomgov (docs/api.md, "Linking"; README).
set(BOOMGOV_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/boomgov)
install(EXPORT boomgov-runtime-targets NAMESPACE boomgov:: DESTINATION ${BOOMGOV_CMAKE_DIR})
install(EXPORT boomgov-compiler-targets NAMESPACE boomgov:: DESTINATION ${BOOMGOV_CMAKE_DIR})
configure_package_config_file(boomgov-config.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/boomgov-config.cmake
  INSTALL_DESTINATION ${BOOMGOV_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/boomgov-config-version.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/boomgov-config.cmake ${CMAKE_CURRENT_BINARY_DIR}/boomgov-config-version.cmake
  DESTINATION ${BOOMGOV_CMAKE_DIR})

set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME boomgov)
set(CPACK_PACKAGE_VENDOR boomgov)
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "Explicit reference governor for boom cranes: site compiler, runtime library, simulator")
set(CPACK_PACKAGE_CONTACT "boomgov maintainers <boomgov@example.org>")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
# The command's and the Python module's shared libraries (OMPL, CGAL's GMP, yaml-cpp, OctoMap,
# libsodium, Boost): dpkg-shlibdeps finds their packages. The headers a program that links the
# static libraries needs come from these -dev packages; the compiler's only when it is used.
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_DEPENDS "libeigen3-dev (>= 3.4), nlohmann-json3-dev (>= 3.10), libsodium-dev, pkgconf | pkg-config")
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "python3, python3-numpy")
set(CPACK_DEBIAN_PACKAGE_SUGGESTS "libcgal-dev, libyaml-cpp-dev, liboctomap-dev")
set(CPACK_DEBIAN_PACKAGE_SECTION science)
include(CPack)
