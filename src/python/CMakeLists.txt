# The Python module flapir: the package src/python/flapir/ with the compiled flapir._core,
# assembled in PROJECT_BINARY_DIR/python/flapir (PYTHONPATH for the tests) and installed into
# FLAPIR_PYTHON_INSTALL_DIR. Built against Debian's /usr/bin/python3, NumPy and pybind11.
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python 3.9 COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.6 CONFIG)
if(NOT Python_FOUND OR NOT pybind11_FOUND)
  message(FATAL_ERROR "The Python module needs python3-dev, pybind11-dev and python3-numpy "
          "(scripts/deps.sh installs them), or configure with -DFLAPIR_BUILD_PYTHON=OFF")
endif()

set(FLAPIR_PYTHON_PACKAGE_DIR ${PROJECT_BINARY_DIR}/python/flapir)
pybind11_add_module(flapir_python_core MODULE bindings.cpp)
set_target_properties(flapir_python_core PROPERTIES OUTPUT_NAME _core
  LIBRARY_OUTPUT_DIRECTORY ${FLAPIR_PYTHON_PACKAGE_DIR})
target_link_libraries(flapir_python_core PRIVATE flapir_run $<BUILD_INTERFACE:flapir_warnings>)

# The pure-Python part and the plotting scripts (flapir.report draws with the package's copy).
set(FLAPIR_PYTHON_FILES ${CMAKE_CURRENT_SOURCE_DIR}/flapir/__init__.py)
set(FLAPIR_PLOT_FILES ${PROJECT_SOURCE_DIR}/scripts/plot_report.py ${PROJECT_SOURCE_DIR}/scripts/flapir_plotting.py)
add_custom_command(TARGET flapir_python_core POST_BUILD
  COMMAND ${CMAKE_COMMAND} -E copy_if_different ${FLAPIR_PYTHON_FILES} ${FLAPIR_PYTHON_PACKAGE_DIR}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${FLAPIR_PYTHON_PACKAGE_DIR}/scripts
  COMMAND ${CMAKE_COMMAND} -E copy_if_different ${FLAPIR_PLOT_FILES} ${FLAPIR_PYTHON_PACKAGE_DIR}/scripts
  COMMENT "Python package flapir")

# Debian's python3 searches PREFIX/lib/python3.X/dist-packages for PREFIX /usr/local.
set(FLAPIR_PYTHON_INSTALL_DIR
    "lib/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/dist-packages"
    CACHE STRING "Where cmake --install puts the Python package flapir (relative: under the prefix)")
install(TARGETS flapir_python_core LIBRARY DESTINATION ${FLAPIR_PYTHON_INSTALL_DIR}/flapir)
install(FILES ${FLAPIR_PYTHON_FILES} DESTINATION ${FLAPIR_PYTHON_INSTALL_DIR}/flapir)
install(FILES ${FLAPIR_PLOT_FILES} DESTINATION ${FLAPIR_PYTHON_INSTALL_DIR}/flapir/scripts)
set(FLAPIR_PYTHON_BUILD_DIR ${PROJECT_BINARY_DIR}/python PARENT_SCOPE)
set(FLAPIR_PYTHON_EXECUTABLE ${Python_EXECUTABLE} PARENT_SCOPE)
