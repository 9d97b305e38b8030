cmake_minimum_required(VERSION 3.18)
project(FlapIR VERSION 0.1.0 LANGUAGES CXX)

# FlapIR: indicial-response blade-element solver for flapping-wing vehicles.
# Layers: flapir_physics (solver core, Eigen only), flapir_opt (optimiser, no physics)
# <- flapir_study (the flapping-wing design problem) <- flapir_io (file formats: YAML, CSV,
# polars) <- flapir_run (runs on disk: checkpoints, run loop, report) <- flapir CLI.

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
include(GNUInstallDirs)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(FLAPIR_WERROR "Treat compiler warnings as errors" OFF)
option(FLAPIR_SANITIZE "Build with address and undefined-behaviour sanitizers" OFF)
option(FLAPIR_BUILD_TESTS "Build the GoogleTest suite" ON)
option(FLAPIR_BUILD_BENCHMARKS "Build the Google Benchmark targets" ON)
option(FLAPIR_BUILD_PYTHON "Build the Python module flapir (pybind11, Debian's python3 and NumPy)" ON)
option(FLAPIR_MPI "Spread optimisation runs over the ranks of an MPI job when MPI is found (libopenmpi-dev)" ON)

# Dependencies: Debian packages only (scripts/deps.sh names them).
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(NLopt REQUIRED CONFIG)
set(FLAPIR_WITH_MPI OFF)
if(FLAPIR_MPI)
  set(MPI_CXX_SKIP_MPICXX ON)  # the C interface from C++, without the deprecated C++ bindings
  find_package(MPI COMPONENTS CXX)
  if(MPI_CXX_FOUND)
    set(FLAPIR_WITH_MPI ON)
  else()
    message(STATUS "MPI not found: flapir runs on one machine's threads (install libopenmpi-dev for cluster runs)")
  endif()
endif()

# Position-independent code, so that the Python module can link the same static libraries;
# no semantic interposition keeps the calls between the solver's functions inlinable.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

# Link-time optimisation: the blade-element loop calls across translation units every step.
include(CheckIPOSupported)
check_ipo_supported(RESULT FLAPIR_IPO OUTPUT FLAPIR_IPO_ERROR)
if(FLAPIR_IPO AND NOT FLAPIR_SANITIZE)
  set(CMAKE_INTERPROCEDURAL_OPTIMIZATION ON)
endif()

add_library(flapir_warnings INTERFACE)
target_compile_options(flapir_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
  -Wno-sign-conversion $<$<BOOL:${FLAPIR_WERROR}>:-Werror>)
# Results identical across builds: no fused multiply-add contraction. The element loops are
# vectorised through `omp simd` (no OpenMP runtime) and need sqrt without errno and selects
# between values that may be inf or NaN (no floating-point traps: IEEE results unchanged).
target_compile_options(flapir_warnings INTERFACE -ffp-contract=off -fopenmp-simd
  -fno-math-errno -fno-trapping-math -fno-semantic-interposition)
if(FLAPIR_SANITIZE)
  target_compile_options(flapir_warnings INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer)
  target_link_options(flapir_warnings INTERFACE -fsanitize=address,undefined)
endif()

add_library(flapir_physics STATIC
  src/physics/motion.cpp
  src/physics/airfoil_polar.cpp
  src/physics/polar_set.cpp
  src/physics/unsteady_section.cpp
  src/physics/leishman_beddoes.cpp
  src/physics/trailing_wake.cpp
  src/physics/lifting_line.cpp
  src/physics/wing.cpp
  src/physics/cycle_extremes.cpp
  src/physics/flapping_mav.cpp
  src/physics/design.cpp
  src/physics/theory.cpp)
target_include_directories(flapir_physics PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(flapir_physics PUBLIC Eigen3::Eigen PRIVATE $<BUILD_INTERFACE:flapir_warnings>)

add_library(flapir_opt STATIC
  src/opt/problem.cpp
  src/opt/test_problems.cpp
  src/opt/pareto.cpp
  src/opt/batch_evaluator.cpp
  src/opt/differential_evolution.cpp
  src/opt/success_history.cpp
  src/opt/local_refinement.cpp)
target_include_directories(flapir_opt PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(flapir_opt PRIVATE NLopt::nlopt $<BUILD_INTERFACE:flapir_warnings>)

add_library(flapir_study STATIC src/study/flapping_problem.cpp src/study/pitching_airfoil.cpp)
target_include_directories(flapir_study PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(flapir_study PUBLIC flapir_physics flapir_opt PRIVATE $<BUILD_INTERFACE:flapir_warnings>)

# The version and the commit the build comes from, refreshed at every build.
set(FLAPIR_VERSION_CPP "${PROJECT_BINARY_DIR}/generated/version.cpp")
add_custom_target(flapir_version_source
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUTPUT=${FLAPIR_VERSION_CPP}
          -DFLAPIR_VERSION=${PROJECT_VERSION} -P ${PROJECT_SOURCE_DIR}/cmake/write_version.cmake
  BYPRODUCTS ${FLAPIR_VERSION_CPP}
  COMMENT "FlapIR version")

add_library(flapir_io STATIC
  ${FLAPIR_VERSION_CPP}
  src/io/config_loader.cpp
  src/io/polar_reader.cpp
  src/io/results_writer.cpp
  src/io/atomic_file.cpp
  src/io/input_error.cpp
  src/io/run_config.cpp)
target_include_directories(flapir_io PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(flapir_io PUBLIC flapir_physics flapir_study PRIVATE yaml-cpp $<BUILD_INTERFACE:flapir_warnings>)
add_dependencies(flapir_io flapir_version_source)

# The run layer: an optimisation run on disk (checkpoints, the run loop, the report).
add_library(flapir_run STATIC
  src/run/checkpoint.cpp
  src/run/run_files.cpp
  src/run/background_task.cpp
  src/run/cluster.cpp
  src/run/optimization_run.cpp
  src/run/report.cpp)
target_include_directories(flapir_run PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(flapir_run PUBLIC flapir_io PRIVATE yaml-cpp $<BUILD_INTERFACE:flapir_warnings>)
# MPI (src/run/cluster.cpp): the C interface, from the main thread of each rank only.
if(FLAPIR_WITH_MPI)
  target_link_libraries(flapir_run PRIVATE MPI::MPI_CXX)
  set_source_files_properties(src/run/cluster.cpp PROPERTIES COMPILE_DEFINITIONS FLAPIR_WITH_MPI=1)
else()
  set_source_files_properties(src/run/cluster.cpp PROPERTIES COMPILE_DEFINITIONS FLAPIR_WITH_MPI=0)
endif()
# flapir report draws its pictures with plot_report.py: installed, from DATADIR/flapir/scripts
# beside the executable's BINDIR; in the build tree, from the source tree's scripts/.
target_compile_definitions(flapir_run PRIVATE FLAPIR_SOURCE_SCRIPTS_DIR="${PROJECT_SOURCE_DIR}/scripts"
  FLAPIR_INSTALLED_SCRIPTS_DIR="${CMAKE_INSTALL_DATADIR}/flapir/scripts"
  FLAPIR_INSTALLED_BIN_DIR="${CMAKE_INSTALL_BINDIR}")

add_executable(flapir src/cli/main.cpp)
target_link_libraries(flapir PRIVATE flapir_run CLI11::CLI11 flapir_warnings)

# The Python module (src/python/): built into PROJECT_BINARY_DIR/python/flapir.
if(FLAPIR_BUILD_PYTHON)
  add_subdirectory(src/python)
endif()

# Installation: the executable, the libraries and headers with a CMake package (flapir::physics,
# flapir::opt, flapir::study, flapir::io, flapir::run), the plotting scripts.
foreach(layer physics opt study io run)
  set_target_properties(flapir_${layer} PROPERTIES EXPORT_NAME ${layer})
  add_library(flapir::${layer} ALIAS flapir_${layer})
endforeach()
install(TARGETS flapir RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS flapir_physics flapir_opt flapir_study flapir_io flapir_run EXPORT flapirTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/flapir DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES scripts/plot_report.py scripts/flapir_plotting.py
        DESTINATION ${CMAKE_INSTALL_DATADIR}/flapir/scripts)
set(FLAPIR_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/flapir)
install(EXPORT flapirTargets NAMESPACE flapir:: DESTINATION ${FLAPIR_CMAKE_DIR})
include(CMakePackageConfigHelpers)
configure_package_config_file(cmake/flapirConfig.cmake.in
  ${PROJECT_BINARY_DIR}/generated/flapirConfig.cmake INSTALL_DESTINATION ${FLAPIR_CMAKE_DIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/generated/flapirConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/generated/flapirConfig.cmake
        ${PROJECT_BINARY_DIR}/generated/flapirConfigVersion.cmake DESTINATION ${FLAPIR_CMAKE_DIR})

if(FLAPIR_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(FLAPIR_BUILD_BENCHMARKS)
  add_subdirectory(tests/benchmarks)
endif()
# The validation gallery's data generator (scripts/validate.sh).
add_executable(validation_gallery EXCLUDE_FROM_ALL tests/gallery/validation_gallery.cpp)
target_link_libraries(validation_gallery PRIVATE flapir_run yaml-cpp flapir_warnings)
target_compile_definitions(validation_gallery PRIVATE FLAPIR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
