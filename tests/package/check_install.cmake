# ctest package.install: installs the build tree into a fresh prefix, builds the consumer
# project against it, runs its programs, and checks that the installed executable and Python
# package report the build's version and draw the report with the installed plotting script.
# Arguments: -DBUILD_DIR= -DSOURCE_DIR= -DWORK_DIR= -DPYTHON= (empty: no Python module)
cmake_minimum_required(VERSION 3.18)

function(run_checked what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE code OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT code EQUAL 0)
    message(FATAL_ERROR "${what} failed (${code}):\n${out}\n${err}")
  endif()
  set(last_output "${out}" PARENT_SCOPE)
endfunction()

file(REMOVE_RECURSE "${WORK_DIR}")
set(prefix "${WORK_DIR}/prefix")
run_checked("cmake --install" ${CMAKE_COMMAND} --install "${BUILD_DIR}" --prefix "${prefix}")
foreach(installed bin/flapir include/flapir/opt/differential_evolution.hpp lib/libflapir_opt.a
        lib/cmake/flapir/flapirConfig.cmake lib/cmake/flapir/flapirConfigVersion.cmake
        share/flapir/scripts/plot_report.py share/flapir/scripts/flapir_plotting.py)
  if(NOT EXISTS "${prefix}/${installed}")
    message(FATAL_ERROR "not installed: ${installed}")
  endif()
endforeach()

# A consumer project: find_package(flapir), link flapir::opt and flapir::physics, run.
run_checked("configuring the consumer" ${CMAKE_COMMAND} -S "${SOURCE_DIR}/tests/package/consumer"
            -B "${WORK_DIR}/consumer" -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_BUILD_TYPE=Release)
if(NOT last_output MATCHES "found flapir [0-9]+\\.[0-9]+\\.[0-9]+ in ${prefix}/lib/cmake/flapir")
  message(FATAL_ERROR "the consumer did not find the installed package:\n${last_output}")
endif()
run_checked("building the consumer" ${CMAKE_COMMAND} --build "${WORK_DIR}/consumer" --parallel 2)
run_checked("optimise_sphere" "${WORK_DIR}/consumer/optimise_sphere")
message(STATUS "optimise_sphere: ${last_output}")
run_checked("flap_a_wing" "${WORK_DIR}/consumer/flap_a_wing")
message(STATUS "flap_a_wing: ${last_output}")

# The installed executable and the installed Python package (when built): the same version.
run_checked("flapir --version" "${prefix}/bin/flapir" --version)
string(STRIP "${last_output}" cli_version)
if(PYTHON)
file(GLOB python_dirs "${prefix}/lib/python3*/dist-packages")
run_checked("import flapir" ${CMAKE_COMMAND} -E env "PYTHONPATH=${python_dirs}" ${PYTHON} -c
            "import flapir\nprint(flapir.__file__)\nprint('flapir ' + flapir.version_text())")
if(NOT last_output MATCHES "^${prefix}/lib/python3[^\n]*/flapir/__init__.py\n(.*)\n$")
  message(FATAL_ERROR "the installed Python package was not the one imported:\n${last_output}")
endif()
if(NOT CMAKE_MATCH_1 STREQUAL cli_version)
  message(FATAL_ERROR "versions differ: '${cli_version}' and '${CMAKE_MATCH_1}'")
endif()
endif()

# The installed executable draws its report with the installed plotting script.
file(MAKE_DIRECTORY "${WORK_DIR}/run")
file(COPY "${SOURCE_DIR}/tests/package/small_run.yaml" "${SOURCE_DIR}/tests/package/small_design.yaml"
     DESTINATION "${WORK_DIR}/run")
run_checked("installed flapir optimize" "${prefix}/bin/flapir" optimize "${WORK_DIR}/run/small_run.yaml"
            -o "${WORK_DIR}/run/out")
run_checked("installed flapir report" "${prefix}/bin/flapir" report "${WORK_DIR}/run/out")
file(READ "${WORK_DIR}/run/out/report/report.md" report)
if(NOT report MATCHES "Pictures drawn by `${prefix}/share/flapir/scripts/plot_report.py`")
  message(FATAL_ERROR "the report was not drawn by the installed script")
endif()
message(STATUS "installed, consumed and versioned: ${cli_version}")
