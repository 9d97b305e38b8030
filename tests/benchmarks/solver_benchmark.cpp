// Solver speed (README "Speed"): the workloads of solver_workloads.hpp, timed; steps in
// microseconds, evaluations in milliseconds.
// Run: build/tests/benchmarks/solver_benchmark
#include <benchmark/benchmark.h>

#include "solver_workloads.hpp"

int main(int argc, char** argv) {
  for (const flapir::bench::Workload& w : flapir::bench::solver_workloads()) {
    benchmark::RegisterBenchmark(w.name.c_str(), [make = w.make](benchmark::State& state) {
      const std::function<double()> repetition = make();
      for (auto _ : state) benchmark::DoNotOptimize(repetition());
      state.SetItemsProcessed(state.iterations());
    })->Unit(w.step ? benchmark::kMicrosecond : benchmark::kMillisecond);
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
