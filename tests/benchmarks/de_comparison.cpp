// FlapIR's optimisers against pagmo2's DE family on the analytic problems, at equal evaluation
// budgets: FlapIR's L-SHADE-NLPSR (the default), L-SHADE and jSO (their own population rules)
// and its classic jDE
// (rand/1/bin and rand/1/exp), pagmo's sade (jDE, rand/1/exp, its default), de1220 (jDE with
// self-adapted mutation variants) and de (rand/1/exp, F 0.8, CR 0.9, its defaults), each
// fixed-population optimiser at populations 20, 50 and 100. Prints one CSV row per problem,
// optimiser and population with the median, best and worst final value over the seeds and
// every seed's value; scripts/compare_de.sh runs it beside SciPy and writes the tables.
// Run: build/tests/benchmarks/de_comparison DIMENSION BUDGET SEEDS
#include <pagmo/algorithm.hpp>
#include <pagmo/algorithms/de.hpp>
#include <pagmo/algorithms/de1220.hpp>
#include <pagmo/algorithms/sade.hpp>
#include <pagmo/population.hpp>
#include <pagmo/problem.hpp>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "flapir/opt/differential_evolution.hpp"
#include "flapir/opt/test_problems.hpp"

namespace {

using flapir::opt::Problem;

constexpr int kPopulations[] = {20, 50, 100};

// FlapIR's analytic problem as a pagmo user-defined problem (the same function for both).
struct PagmoProblem {
  std::shared_ptr<const Problem> problem;
  pagmo::vector_double fitness(const pagmo::vector_double& x) const {
    return {problem->evaluate(x).objectives[0]};
  }
  std::pair<pagmo::vector_double, pagmo::vector_double> get_bounds() const {
    return {problem->lower_bounds(), problem->upper_bounds()};
  }
};

// One CSV row: the median, best and worst final values and every seed's, ';'-separated.
void print(const std::string& problem, std::size_t dimension, const std::string& optimiser,
           int population, long long budget, const std::vector<double>& v) {
  std::vector<double> sorted = v;
  std::sort(sorted.begin(), sorted.end());
  std::printf("%s,%zu,%s,%d,%lld,%.6e,%.6e,%.6e,", problem.c_str(), dimension, optimiser.c_str(),
              population, budget, sorted[sorted.size() / 2], sorted.front(), sorted.back());
  for (std::size_t i = 0; i < v.size(); ++i) std::printf("%s%.6e", i ? ";" : "", v[i]);
  std::printf("\n");
  std::fflush(stdout);
}

double flapir_run(const Problem& problem, flapir::opt::DeSettings s) {
  const flapir::opt::BatchEvaluator evaluator(problem, 1);
  const flapir::opt::DifferentialEvolution de(problem, s);
  const flapir::opt::DeState state = de.run(evaluator);
  return state.population[de.best_index(state)].evaluation.objectives[0];
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 4) {
    std::fprintf(stderr, "usage: de_comparison DIMENSION BUDGET SEEDS\n");
    return 2;
  }
  const std::size_t dimension = static_cast<std::size_t>(std::atoi(argv[1]));
  const long long budget = std::atoll(argv[2]);
  const int seeds = std::atoi(argv[3]);
  std::printf("problem,dimension,optimiser,population,evaluations,median,best,worst,values\n");
  for (const std::string& name : flapir::opt::single_objective_test_problems()) {
    const std::shared_ptr<const Problem> problem = flapir::opt::make_test_problem(name, dimension);
    const auto run_seeds = [&](const std::function<double(unsigned)>& one) {
      std::vector<double> finals;
      for (int seed = 1; seed <= seeds; ++seed) finals.push_back(one(static_cast<unsigned>(seed)));
      return finals;
    };
    // FlapIR's success-history DE with its own population rules.
    for (const auto algorithm : {flapir::opt::Algorithm::kJso, flapir::opt::Algorithm::kLshade,
                                 flapir::opt::Algorithm::kLshadeNlpsr}) {
      flapir::opt::DeSettings s;
      s.algorithm = algorithm;
      s.max_evaluations = budget;
      const int population = flapir::opt::DifferentialEvolution::initial_population(s, dimension);
      print(name, dimension, std::string("FlapIR ") + flapir::opt::algorithm_title(algorithm),
            population, budget, run_seeds([&](unsigned seed) {
              s.seed = seed;
              return flapir_run(*problem, s);
            }));
    }
    for (const int population : kPopulations) {
      const unsigned generations = static_cast<unsigned>(budget / population - 1);
      for (const auto crossover : {flapir::opt::Crossover::kBinomial, flapir::opt::Crossover::kExponential}) {
        flapir::opt::DeSettings s;
        s.algorithm = flapir::opt::Algorithm::kClassic;
        s.crossover = crossover;
        s.population = population;
        s.max_generations = 0;
        s.max_evaluations = budget;
        print(name, dimension,
              crossover == flapir::opt::Crossover::kBinomial ? "FlapIR jDE rand/1/bin" : "FlapIR jDE rand/1/exp",
              population, budget, run_seeds([&](unsigned seed) {
                s.seed = seed;
                return flapir_run(*problem, s);
              }));
      }
      // pagmo at its defaults, with ftol = xtol = 0 so that only the budget stops it.
      const auto pagmo_run = [&](const pagmo::algorithm& algo, unsigned seed) {
        pagmo::population pop{pagmo::problem{PagmoProblem{problem}},
                              static_cast<pagmo::population::size_type>(population), seed};
        return algo.evolve(pop).champion_f()[0];
      };
      print(name, dimension, "pagmo sade", population, budget, run_seeds([&](unsigned seed) {
              return pagmo_run(pagmo::algorithm{pagmo::sade(generations, 2u, 1u, 0.0, 0.0, false, seed)}, seed);
            }));
      print(name, dimension, "pagmo de1220", population, budget, run_seeds([&](unsigned seed) {
              return pagmo_run(pagmo::algorithm{pagmo::de1220(generations, pagmo::de1220_statics<void>::allowed_variants,
                                                              1u, 0.0, 0.0, false, seed)},
                               seed);
            }));
      print(name, dimension, "pagmo de", population, budget, run_seeds([&](unsigned seed) {
              return pagmo_run(pagmo::algorithm{pagmo::de(generations, 0.8, 0.9, 2u, 0.0, 0.0, seed)}, seed);
            }));
    }
  }
  return 0;
}
