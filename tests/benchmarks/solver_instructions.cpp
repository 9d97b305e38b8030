// Runs one workload of solver_workloads.hpp a given number of times, for callgrind's
// instruction count (scripts/count_instructions.sh runs it with 0 and N repetitions and
// reports the difference per repetition, so that loading the design is not counted).
// Usage: solver_instructions WORKLOAD REPETITIONS   (WORKLOAD: a solver_benchmark name)
//        solver_instructions --list                  (the workloads, one per line)
// Exit 2 with the valid names for an unknown workload.
#include <cstdio>
#include <cstdlib>
#include <string>

#include "solver_workloads.hpp"

int main(int argc, char** argv) {
  const auto workloads = flapir::bench::solver_workloads();
  if (argc == 2 && std::string(argv[1]) == "--list") {
    for (const auto& w : workloads) std::printf("%s\n", w.name.c_str());
    return 0;
  }
  const char* count = argc == 3 ? argv[2] : "";
  char* end = nullptr;
  const long repetitions = std::strtol(count, &end, 10);
  const flapir::bench::Workload* chosen = nullptr;
  for (const auto& w : workloads)
    if (argc == 3 && w.name == argv[1]) chosen = &w;
  if (!chosen || end == count || *end != '\0' || repetitions < 0) {
    std::fprintf(stderr, "usage: %s WORKLOAD REPETITIONS (>= 0); workloads:", argv[0]);
    for (const auto& w : workloads) std::fprintf(stderr, " %s", w.name.c_str());
    std::fprintf(stderr, "\n");
    return 2;
  }
  const std::function<double()> repetition = chosen->make();
  double sum = 0.0;
  for (long r = 0; r < repetitions; ++r) sum += repetition();
  std::printf("%s x %ld: %.12g\n", chosen->name.c_str(), repetitions, sum);
  return 0;
}
