// Optimiser speed (README "Speed"): parallel evaluation of a generation of the default
// problem, the optimiser's own cost per evaluation on an analytic problem (beside pagmo2's de
// when libpagmo-dev is installed), and the share of a whole default run (files included) that
// is not spent in evaluations.
// Run: build/tests/benchmarks/optimizer_benchmark
#include <benchmark/benchmark.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "flapir/run/optimization_run.hpp"
#include "flapir/io/run_config.hpp"
#include "flapir/opt/differential_evolution.hpp"
#include "flapir/opt/test_problems.hpp"

#ifdef FLAPIR_HAVE_PAGMO
#include <pagmo/algorithm.hpp>
#include <pagmo/algorithms/de.hpp>
#include <pagmo/population.hpp>
#include <pagmo/problem.hpp>
#endif

namespace {

namespace fs = std::filesystem;

const std::string kDefaultRun = std::string(FLAPIR_SOURCE_DIR) + "/configs/default.yaml";

flapir::study::FlappingProblem default_problem() {
  const flapir::io::RunConfig c = flapir::io::load_run_config(kDefaultRun);
  return {c.base, c.variables, c.objectives, c.constraints, c.max_out_of_polar_fraction};
}

// The time per evaluation since t0 (ns_per_evaluation) over `evaluations`.
void count_ns_per_evaluation(benchmark::State& state, std::chrono::steady_clock::time_point t0,
                             long long evaluations) {
  const double ns =
      std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - t0).count();
  state.counters["ns_per_evaluation"] = ns / static_cast<double>(evaluations);
}

// Whole runs of `de` while the benchmark lasts, timed per evaluation.
void time_runs(benchmark::State& state, const flapir::opt::DifferentialEvolution& de,
               const flapir::opt::Evaluator& evaluator) {
  long long evaluations = 0;
  const auto t0 = std::chrono::steady_clock::now();
  for (auto _ : state) evaluations += de.run(evaluator).evaluations;
  count_ns_per_evaluation(state, t0, evaluations);
}

// One generation (50 designs, the default run's population, drawn uniformly in the bounds) evaluated on
// 1 or 2 threads; compare the two times for the speed-up.
void BM_DefaultGeneration(benchmark::State& state) {
  const flapir::study::FlappingProblem problem = default_problem();
  const auto lo = problem.lower_bounds(), hi = problem.upper_bounds();
  std::vector<std::vector<double>> xs(50);
  for (std::size_t i = 0; i < xs.size(); ++i) {
    flapir::opt::Random rng(1, 0, i);
    for (std::size_t j = 0; j < lo.size(); ++j) xs[i].push_back(rng.uniform(lo[j], hi[j]));
  }
  const flapir::opt::BatchEvaluator evaluator(problem, static_cast<int>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(evaluator.evaluate(xs));
  state.SetItemsProcessed(state.iterations() * static_cast<long>(xs.size()));
}
BENCHMARK(BM_DefaultGeneration)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

// A whole run on the 10-D sphere, 50 members, 10,050 evaluations, one or two threads: the
// evaluation costs nanoseconds, so the time per evaluation (ns_per_evaluation) is the
// optimiser's own overhead, thread hand-over included. Arg 0: classic DE, rand/1/bin with
// F = 0.5, CR = 0.9 (like pagmo's de below); 1: L-SHADE (population 50 shrinking linearly to
// 4); 2: L-SHADE-NLPSR, the default (50 shrinking to 4 on NL-SHADE-RSP's curve: more
// generations of small populations).
void BM_SphereRun(benchmark::State& state) {
  const auto problem = flapir::opt::make_test_problem("sphere", 10);
  flapir::opt::DeSettings s;
  s.algorithm = state.range(0) == 0   ? flapir::opt::Algorithm::kClassic
                : state.range(0) == 1 ? flapir::opt::Algorithm::kLshade
                                      : flapir::opt::Algorithm::kLshadeNlpsr;
  s.self_adaptive = false;
  s.population = 50;
  s.max_generations = 200;
  const flapir::opt::DifferentialEvolution de(*problem, s);
  time_runs(state, de, flapir::opt::BatchEvaluator(*problem, static_cast<int>(state.range(1))));
}
BENCHMARK(BM_SphereRun)
    ->ArgsProduct({{0, 1, 2}, {1, 2}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// The optimiser's own time per evaluation at the populations of a cluster run (a design per
// core): 20 generations' worth of the 5-D sphere on one thread. Arg 0: classic DE (rand/1/bin,
// 20 generations); 1: L-SHADE (budget 20 x population, the population shrinking from its
// initial size, the archive trimmed every generation). Arg 1: the (initial) population.
void BM_LargePopulationRun(benchmark::State& state) {
  const auto problem = flapir::opt::make_test_problem("sphere", 5);
  flapir::opt::DeSettings s;
  s.algorithm =
      state.range(0) == 0 ? flapir::opt::Algorithm::kClassic : flapir::opt::Algorithm::kLshade;
  s.self_adaptive = false;
  s.population = static_cast<int>(state.range(1));
  if (state.range(0) == 0)
    s.max_generations = 20;
  else
    s.max_evaluations = 20 * state.range(1);
  const flapir::opt::DifferentialEvolution de(*problem, s);
  time_runs(state, de, flapir::opt::BatchEvaluator(*problem, 1));
}
BENCHMARK(BM_LargePopulationRun)
    ->ArgsProduct({{0, 1}, {1024, 4096}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

#ifdef FLAPIR_HAVE_PAGMO
// The same run with pagmo2's de (rand/1/bin, F = 0.5, CR = 0.9, 50 members, 200 generations),
// single-threaded as pagmo's algorithms are, for the side-by-side overhead.
struct PagmoSphere {
  pagmo::vector_double fitness(const pagmo::vector_double& x) const {
    double f = 0.0;
    for (double v : x) f += v * v;
    return {f};
  }
  std::pair<pagmo::vector_double, pagmo::vector_double> get_bounds() const {
    return {pagmo::vector_double(10, -5.12), pagmo::vector_double(10, 5.12)};
  }
};
void BM_SphereRunPagmoDe(benchmark::State& state) {
  long long evaluations = 0;
  unsigned seed = 1;
  const auto t0 = std::chrono::steady_clock::now();
  for (auto _ : state) {
    pagmo::population pop{pagmo::problem{PagmoSphere{}}, 50u, seed};
    pagmo::algorithm algo{pagmo::de(200u, 0.5, 0.9, 7u, 0.0, 0.0, seed++)};
    benchmark::DoNotOptimize(algo.evolve(pop).champion_f());
    evaluations += 50 * 201;
  }
  count_ns_per_evaluation(state, t0, evaluations);
}
BENCHMARK(BM_SphereRunPagmoDe)->Unit(benchmark::kMillisecond)->UseRealTime();
#endif

// The whole default run (1 or 2 threads, with logs, checkpoints and refinement) against the
// summed time of its evaluations (evaluations.csv): overhead_percent = 1 - sum / (threads x
// wall time) is everything else, load imbalance between the threads included.
void BM_DefaultRunOverhead(benchmark::State& state) {
  const fs::path dir = fs::temp_directory_path() / "flapir_run_benchmark";
  const fs::path run_file = fs::temp_directory_path() / "flapir_run_benchmark.yaml";
  {
    std::ifstream in(kDefaultRun);
    std::stringstream text;
    text << in.rdbuf();
    std::string s = text.str();
    s.replace(s.find("design: default_design.yaml"), 27,
              "design: " + std::string(FLAPIR_SOURCE_DIR) + "/configs/default_design.yaml");
    std::ofstream(run_file) << s;
  }
  double overhead = 0.0, wall = 0.0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    flapir::run::RunOptions options;
    options.threads = static_cast<int>(state.range(0));
    flapir::run::launch_optimization(run_file.string(), dir.string(), true, options);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    state.PauseTiming();
    std::ifstream log(dir / "evaluations.csv");
    std::string line;
    std::getline(log, line);
    double evaluating = 0.0;
    while (std::getline(log, line)) {
      // time_s is the third field from the end (before failure, which is empty here).
      std::size_t end = line.rfind(','), start = line.rfind(',', end - 1);
      evaluating += std::stod(line.substr(start + 1, end - start - 1));
    }
    overhead += seconds - evaluating / static_cast<double>(state.range(0));
    wall += seconds;
    state.ResumeTiming();
  }
  state.counters["overhead_percent"] = 100.0 * overhead / wall;
  fs::remove_all(dir);
  fs::remove(run_file);
}
BENCHMARK(BM_DefaultRunOverhead)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->Iterations(1)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
