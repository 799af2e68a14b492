# The Python module `boomgov` (docs/python.md) for Debian's python3, built when pybind11 and the
# Python headers are installed (tools/deps installs them). Not under sanitizers: an ASan module
# needs the interpreter started with libasan preloaded; the C API's test covers that ground.
if(BOOMGOV_SANITIZE OR BOOMGOV_FUZZ)
  return()
endif()
# Debian's interpreter, not whatever python3 comes first on PATH (pyenv, a venv).
if(NOT Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python COMPONENTS Interpreter Development.Module QUIET)
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 CONFIG QUIET)
if(NOT Python_FOUND OR NOT pybind11_FOUND)
  message(STATUS "boomgov: Python module not built (needs pybind11-dev and python3-dev)")
  return()
endif()
pybind11_add_module(boomgov_python MODULE NO_EXTRAS boomgov_module.cpp)  # NO_EXTRAS: no LTO (a slow serial link)
set_target_properties(boomgov_python PROPERTIES OUTPUT_NAME boomgov LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python)
target_link_libraries(boomgov_python PRIVATE boomgov::compiler boomgov::runtime boomgov::verify_files boomgov_warnings)
# The command line's exit codes (one table), for boomgov.verify's exit_code.
target_include_directories(boomgov_python PRIVATE ${PROJECT_SOURCE_DIR}/tools/boomgov)
set(BOOMGOV_PYTHON_DIR ${PROJECT_BINARY_DIR}/python CACHE INTERNAL "where the boomgov module is built")
set(BOOMGOV_PYTHON ${Python_EXECUTABLE} CACHE INTERNAL "the interpreter it is built for")
# Debian's python3 reads PREFIX/lib/python3/dist-packages (/usr/lib/python3/dist-packages for the package).
install(TARGETS boomgov_python LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/python3/dist-packages)
