// FlapIR's Pareto optimisers (DEMO with hypervolume truncation, GDE3) against pagmo2's NSGA-II
// on ZDT1, 2, 3 (30 variables), ZDT4, ZDT6 (10) and DTLZ2 (three objectives, 12 variables),
// at equal budgets and populations. NSGA-II runs at pagmo's defaults (crossover 0.95,
// eta_c 10, mutation 0.01 per variable, eta_m 50) and at Deb's published settings (crossover
// 0.9, eta_c 20, mutation 1/n, eta_m 20). Each run's score is the hypervolume of its final
// population's first front against 1.1 in every objective (the true front's is printed beside
// it); a seed has failed when its hypervolume is below half the true front's (a front collapsed
// towards one point, or stuck on a local front). Prints one CSV row per problem and optimiser
// with the median, worst and best hypervolume, the failed seeds, and every seed's value;
// scripts/compare_pareto.sh writes the table.
// Run: build/tests/benchmarks/pareto_comparison POPULATION EVALUATIONS SEEDS [PROBLEM...]
#include <pagmo/algorithm.hpp>
#include <pagmo/algorithms/nsga2.hpp>
#include <pagmo/population.hpp>
#include <pagmo/problem.hpp>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "flapir/opt/differential_evolution.hpp"
#include "flapir/opt/pareto.hpp"
#include "flapir/opt/test_problems.hpp"

namespace {

using flapir::opt::Problem;
using Front = std::vector<std::vector<double>>;

struct Case {
  const char* name;
  std::size_t dimension;
};
constexpr Case kCases[] = {{"zdt1", 30}, {"zdt2", 30}, {"zdt3", 30}, {"zdt4", 10}, {"zdt6", 10}, {"dtlz2", 12}};

// FlapIR's analytic problem as a pagmo user-defined problem (the same function for both).
struct PagmoProblem {
  std::shared_ptr<const Problem> problem;
  pagmo::vector_double fitness(const pagmo::vector_double& x) const { return problem->evaluate(x).objectives; }
  pagmo::vector_double::size_type get_nobj() const { return problem->objectives(); }
  std::pair<pagmo::vector_double, pagmo::vector_double> get_bounds() const {
    return {problem->lower_bounds(), problem->upper_bounds()};
  }
};

// The first front of `points` without repeats.
Front first_front(const Front& points) {
  std::vector<flapir::opt::Evaluation> e(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) e[i].objectives = points[i];
  const std::vector<std::vector<std::size_t>> fronts = flapir::opt::non_dominated_fronts(e);
  std::set<std::vector<double>> unique;
  for (std::size_t i : fronts.front()) unique.insert(points[i]);
  return {unique.begin(), unique.end()};
}

double score(const Front& population, const std::vector<double>& reference) {
  return flapir::opt::hypervolume(first_front(population), reference);
}

void print(const std::string& problem, const std::string& optimiser, int population, long long budget,
           double truth, const std::vector<double>& hv) {
  const auto failed = std::count_if(hv.begin(), hv.end(), [&](double v) { return v < 0.5 * truth; });
  std::vector<double> sorted = hv;
  std::sort(sorted.begin(), sorted.end());
  std::printf("%s,%s,%d,%lld,%.6f,%.6f,%.6f,%.6f,%ld,", problem.c_str(), optimiser.c_str(), population, budget,
              truth, sorted[sorted.size() / 2], sorted.front(), sorted.back(), static_cast<long>(failed));
  for (std::size_t i = 0; i < hv.size(); ++i) std::printf("%s%.6f", i ? ";" : "", hv[i]);
  std::printf("\n");
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 4) {
    std::fprintf(stderr, "usage: pareto_comparison POPULATION EVALUATIONS SEEDS [PROBLEM...]\n");
    return 2;
  }
  const int population = std::atoi(argv[1]);
  const long long budget = std::atoll(argv[2]);
  const int seeds = std::atoi(argv[3]);
  const std::vector<std::string> only(argv + 4, argv + argc);
  const unsigned generations = static_cast<unsigned>(budget / population - 1);
  std::printf("problem,optimiser,population,evaluations,true_front_hypervolume,median,worst,best,"
              "failed_seeds,values\n");
  for (const Case& c : kCases) {
    if (!only.empty() && std::find(only.begin(), only.end(), c.name) == only.end()) continue;
    const std::shared_ptr<const Problem> problem = flapir::opt::make_test_problem(c.name, c.dimension);
    const std::vector<double> reference(problem->objectives(), 1.1);
    const double truth = flapir::opt::true_front_hypervolume(c.name, reference[0]);
    const auto run_seeds = [&](const std::function<Front(unsigned)>& one) {
      std::vector<double> v;
      for (int seed = 1; seed <= seeds; ++seed) v.push_back(score(one(static_cast<unsigned>(seed)), reference));
      return v;
    };
    for (const auto algorithm : {flapir::opt::Algorithm::kDemo, flapir::opt::Algorithm::kClassic}) {
      flapir::opt::DeSettings s;
      s.algorithm = algorithm;
      s.population = population;
      s.max_generations = 0;
      s.max_evaluations = budget;
      print(c.name, algorithm == flapir::opt::Algorithm::kDemo ? "FlapIR DEMO" : "FlapIR GDE3", population,
            budget, truth, run_seeds([&](unsigned seed) {
              s.seed = seed;
              const flapir::opt::BatchEvaluator evaluator(*problem, 1);
              const flapir::opt::DeState state = flapir::opt::DifferentialEvolution(*problem, s).run(evaluator);
              Front f;
              for (const auto& ind : state.population) f.push_back(ind.evaluation.objectives);
              return f;
            }));
    }
    const double n = static_cast<double>(c.dimension);
    const auto nsga2_run = [&](const pagmo::nsga2& algo, unsigned seed) {
      pagmo::population pop{pagmo::problem{PagmoProblem{problem}},
                            static_cast<pagmo::population::size_type>(population), seed};
      return pagmo::algorithm{algo}.evolve(pop).get_f();
    };
    print(c.name, "pagmo nsga2 (its defaults)", population, budget, truth, run_seeds([&](unsigned seed) {
            return nsga2_run(pagmo::nsga2(generations, 0.95, 10.0, 0.01, 50.0, seed), seed);
          }));
    print(c.name, "pagmo nsga2 (Deb's settings)", population, budget, truth, run_seeds([&](unsigned seed) {
            return nsga2_run(pagmo::nsga2(generations, 0.9, 20.0, 1.0 / n, 20.0, seed), seed);
          }));
  }
  return 0;
}
