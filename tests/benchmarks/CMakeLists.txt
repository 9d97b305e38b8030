# Google Benchmark targets (speed is measured here, never asserted in unit tests).
find_package(benchmark REQUIRED)
add_executable(solver_benchmark solver_benchmark.cpp)
target_link_libraries(solver_benchmark PRIVATE flapir_run benchmark::benchmark flapir_warnings)
target_compile_definitions(solver_benchmark PRIVATE FLAPIR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_executable(solver_instructions solver_instructions.cpp)
target_link_libraries(solver_instructions PRIVATE flapir_run flapir_warnings)
target_compile_definitions(solver_instructions PRIVATE FLAPIR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_executable(optimizer_benchmark optimizer_benchmark.cpp)
target_link_libraries(optimizer_benchmark PRIVATE flapir_run benchmark::benchmark flapir_warnings)
target_compile_definitions(optimizer_benchmark PRIVATE FLAPIR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# FlapIR's DE against pagmo2 (optional: libpagmo-dev, installed by scripts/compare_de.sh).
find_package(Pagmo QUIET CONFIG)
if(Pagmo_FOUND)
  target_link_libraries(optimizer_benchmark PRIVATE Pagmo::pagmo)
  target_compile_definitions(optimizer_benchmark PRIVATE FLAPIR_HAVE_PAGMO)
  add_executable(de_comparison de_comparison.cpp)
  target_link_libraries(de_comparison PRIVATE flapir_opt Pagmo::pagmo)
  add_executable(pareto_comparison pareto_comparison.cpp)
  target_link_libraries(pareto_comparison PRIVATE flapir_opt Pagmo::pagmo)
endif()

# The instruction-count driver runs a workload, and refuses an unknown one with exit 2.
add_test(NAME benchmarks.solver_instructions COMMAND solver_instructions BM_StepFiniteSpan50 3)
add_test(NAME benchmarks.solver_instructions_unknown_workload
         COMMAND sh -c "$<TARGET_FILE:solver_instructions> BM_NoSuchWorkload 1 2>&1 | grep -q 'workloads: BM_StepFiniteSpan50 '; s=\$?; $<TARGET_FILE:solver_instructions> BM_NoSuchWorkload 1 2>/dev/null; test \$? -eq 2 && test \$s -eq 0")
set_tests_properties(benchmarks.solver_instructions PROPERTIES LABELS unit
                     PASS_REGULAR_EXPRESSION "BM_StepFiniteSpan50 x 3: [0-9]")
set_tests_properties(benchmarks.solver_instructions_unknown_workload PROPERTIES LABELS unit)
