# One test executable per unit; CTest labels: unit, validation, cli.
find_package(GTest REQUIRED)
include(GoogleTest)

function(flapir_test name label)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE flapir_io flapir_opt GTest::gtest_main flapir_warnings)
  target_compile_definitions(${name} PRIVATE
    FLAPIR_SOURCE_DIR="${PROJECT_SOURCE_DIR}" FLAPIR_BINARY="$<TARGET_FILE:flapir>")
  gtest_discover_tests(${name} PROPERTIES LABELS ${label} DISCOVERY_TIMEOUT 60)
endfunction()

flapir_test(motion_test unit)
flapir_test(airfoil_polar_test unit)
flapir_test(wagner_test validation)
flapir_test(theodorsen_test validation)
flapir_test(lifting_line_test validation)
flapir_test(flapping_mav_test validation)
flapir_test(config_loader_test unit)
flapir_test(allocation_test unit)
flapir_test(fast_math_test unit)
flapir_test(pareto_test unit)
flapir_test(differential_evolution_test validation)
flapir_test(cli_test cli)
