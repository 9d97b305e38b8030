// FlapIR's DE against pagmo2's `de` on the analytic problems, at equal evaluation budgets and
// the same strategy and settings (rand/1/bin, F = 0.5, CR = 0.9, 50 members, 10 variables):
// prints one CSV row per problem and optimiser with the median, best and worst final value
// over 101 seeds (by default), and every seed's value. scripts/compare_de.sh runs it beside SciPy and writes the README table.
// Run: build/tests/benchmarks/de_comparison [budget [seeds]]
#include <pagmo/algorithms/de.hpp>
#include <pagmo/population.hpp>
#include <pagmo/problem.hpp>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include "flapir/opt/differential_evolution.hpp"
#include "flapir/opt/test_problems.hpp"

namespace {

constexpr std::size_t kDimension = 10;
constexpr int kPopulation = 50;
constexpr double kF = 0.5, kCR = 0.9;

// FlapIR's analytic problem as a pagmo user-defined problem (the same function for both).
struct PagmoProblem {
  std::shared_ptr<const flapir::opt::Problem> problem;
  pagmo::vector_double fitness(const pagmo::vector_double& x) const {
    return {problem->evaluate(x).objectives[0]};
  }
  std::pair<pagmo::vector_double, pagmo::vector_double> get_bounds() const {
    return {problem->lower_bounds(), problem->upper_bounds()};
  }
};

// One CSV row: the median, best and worst final values and every seed's, ';'-separated.
void print(const char* problem, const char* optimiser, long long budget, std::vector<double> v) {
  std::vector<double> sorted = v;
  std::sort(sorted.begin(), sorted.end());
  std::printf("%s,%s,%lld,%.6e,%.6e,%.6e,", problem, optimiser, budget, sorted[sorted.size() / 2],
              sorted.front(), sorted.back());
  for (std::size_t i = 0; i < v.size(); ++i) std::printf("%s%.6e", i ? ";" : "", v[i]);
  std::printf("\n");
}

}  // namespace

int main(int argc, char** argv) {
  const long long budget = argc > 1 ? std::atoll(argv[1]) : 50000;
  const int seeds = argc > 2 ? std::atoi(argv[2]) : 101;
  const unsigned generations = static_cast<unsigned>(budget / kPopulation - 1);
  std::printf("problem,optimiser,evaluations,median,best,worst,values\n");
  for (const char* name : {"sphere", "rosenbrock", "rastrigin", "ackley"}) {
    std::shared_ptr<const flapir::opt::Problem> problem =
        flapir::opt::make_test_problem(name, kDimension);
    const flapir::opt::BatchEvaluator evaluator(*problem, 1);
    for (const bool adaptive : {false, true}) {
      std::vector<double> finals;
      for (int seed = 1; seed <= seeds; ++seed) {
        flapir::opt::DeSettings s;
        s.strategy = flapir::opt::Strategy::kRand1;
        s.crossover = flapir::opt::Crossover::kBinomial;
        s.population = kPopulation;
        s.f = kF;
        s.cr = kCR;
        s.self_adaptive = adaptive;
        s.max_generations = 0;
        s.max_evaluations = budget;
        s.seed = static_cast<std::uint64_t>(seed);
        const flapir::opt::DifferentialEvolution de(*problem, s);
        const flapir::opt::DeState state = de.run(evaluator);
        finals.push_back(state.population[de.best_index(state)].evaluation.objectives[0]);
      }
      print(name, adaptive ? "FlapIR jDE rand/1/bin" : "FlapIR rand/1/bin", budget, finals);
    }
    std::vector<double> finals;
    for (int seed = 1; seed <= seeds; ++seed) {
      pagmo::problem prob{PagmoProblem{problem}};
      pagmo::population pop{prob, static_cast<pagmo::population::size_type>(kPopulation),
                            static_cast<unsigned>(seed)};
      // variant 7 = rand/1/bin; ftol = xtol = 0 so that only the budget stops it.
      pagmo::algorithm algo{pagmo::de(generations, kF, kCR, 7u, 0.0, 0.0, static_cast<unsigned>(seed))};
      pop = algo.evolve(pop);
      finals.push_back(pop.champion_f()[0]);
    }
    print(name, "pagmo2 de rand/1/bin", budget, finals);
  }
  return 0;
}
