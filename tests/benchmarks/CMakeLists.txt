# Google Benchmark targets (speed is measured here, never asserted in unit tests).
find_package(benchmark REQUIRED)
add_executable(solver_benchmark solver_benchmark.cpp)
target_link_libraries(solver_benchmark PRIVATE flapir_run benchmark::benchmark flapir_warnings)
target_compile_definitions(solver_benchmark PRIVATE FLAPIR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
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
