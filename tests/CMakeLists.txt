# One test executable per unit; CTest labels: unit, validation, cli, mpi and slurm (built
# with MPI), python, package.
find_package(GTest REQUIRED)
include(GoogleTest)

function(flapir_test name label)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE flapir_run flapir_opt GTest::gtest_main flapir_warnings)
  target_compile_definitions(${name} PRIVATE
    FLAPIR_SOURCE_DIR="${PROJECT_SOURCE_DIR}" FLAPIR_BINARY="$<TARGET_FILE:flapir>")
  gtest_discover_tests(${name} PROPERTIES LABELS ${label} DISCOVERY_TIMEOUT 60)
endfunction()

flapir_test(motion_test unit)
flapir_test(airfoil_polar_test unit)
flapir_test(wagner_test validation)
flapir_test(theodorsen_test validation)
flapir_test(lifting_line_test validation)
flapir_test(cycle_extremes_test unit)
flapir_test(flapping_mav_test validation)
flapir_test(body_motion_test validation)
flapir_test(config_loader_test unit)
flapir_test(allocation_test unit)
flapir_test(fast_math_test unit)
flapir_test(section_array_test unit)
flapir_test(dynamic_stall_test validation)
target_link_libraries(dynamic_stall_test PRIVATE yaml-cpp)
flapir_test(pareto_test unit)
flapir_test(batch_evaluator_test unit)
flapir_test(differential_evolution_test validation)
flapir_test(local_refinement_test unit)
flapir_test(flapping_problem_test unit)
flapir_test(run_config_test unit)
flapir_test(checkpoint_test unit)
flapir_test(cli_test cli)
flapir_test(optimize_cli_test cli)
flapir_test(run_faults_test cli)
flapir_test(background_task_test unit)
target_include_directories(background_task_test PRIVATE ${PROJECT_SOURCE_DIR}/src/run)
flapir_test(report_test cli)
flapir_test(trailing_wake_test validation)
# Runs on the ranks of an MPI job (mpirun --oversubscribe).
if(FLAPIR_WITH_MPI AND MPIEXEC_EXECUTABLE)
  add_executable(cluster_test cluster_test.cpp)
  target_link_libraries(cluster_test PRIVATE flapir_run GTest::gtest_main flapir_warnings)
  target_compile_definitions(cluster_test PRIVATE FLAPIR_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    FLAPIR_BINARY="$<TARGET_FILE:flapir>" FLAPIR_MPIEXEC="${MPIEXEC_EXECUTABLE}")
  gtest_discover_tests(cluster_test DISCOVERY_TIMEOUT 60 PROPERTIES LABELS mpi)
  # scripts/flapir.sbatch through a one-node Slurm started by the test (root, slurm-wlm, munge;
  # skipped without them).
  add_test(NAME slurm.example
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm/check_slurm_example.sh $<TARGET_FILE:flapir>
                   ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/slurm_example)
  # COST: started first, since it mostly waits (Slurm's two-minute requeue delay).
  set_tests_properties(slurm.example PROPERTIES LABELS slurm SKIP_RETURN_CODE 77 TIMEOUT 600 COST 10000)
endif()

# The Python module's tests (pytest), against the package assembled in the build tree.
if(FLAPIR_BUILD_PYTHON)
  add_test(NAME python.module
           COMMAND ${FLAPIR_PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python)
  set_tests_properties(python.module PROPERTIES LABELS python
    ENVIRONMENT "PYTHONPATH=${FLAPIR_PYTHON_BUILD_DIR};PYTHONDONTWRITEBYTECODE=1;FLAPIR_SOURCE_DIR=${PROJECT_SOURCE_DIR};FLAPIR_BINARY=$<TARGET_FILE:flapir>")
endif()

# cmake --install into a fresh prefix, and a project of its own built against it.
set(FLAPIR_TEST_PYTHON "")
if(FLAPIR_BUILD_PYTHON)
  set(FLAPIR_TEST_PYTHON ${FLAPIR_PYTHON_EXECUTABLE})
endif()
add_test(NAME package.install
         COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                 -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/package_install -DPYTHON=${FLAPIR_TEST_PYTHON}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/package/check_install.cmake)
set_tests_properties(package.install PROPERTIES LABELS package)
