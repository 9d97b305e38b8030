// Differential Evolution on analytic problems: each strategy and crossover, jDE, bounds,
// feasibility rules, failed evaluations, GDE3 on ZDT1-3 and DEMO on ZDT1-4, 6 and DTLZ2 against the known fronts, and
// bit-identical results across thread counts and across an interrupted-and-continued run.
#include "flapir/opt/differential_evolution.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <set>
#include <stdexcept>

#include "flapir/opt/pareto.hpp"
#include "flapir/opt/test_problems.hpp"

namespace flapir::opt {
namespace {

double best_objective(const DifferentialEvolution& de, const DeState& s) {
  return s.population[de.best_index(s)].evaluation.objectives[0];
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

TEST(TestProblems, KnownOptima) {
  const std::vector<double> zero(5, 0.0), one(5, 1.0);
  EXPECT_EQ(make_test_problem("sphere", 5)->evaluate(zero).objectives[0], 0.0);
  EXPECT_EQ(make_test_problem("rosenbrock", 5)->evaluate(one).objectives[0], 0.0);
  EXPECT_NEAR(make_test_problem("rastrigin", 5)->evaluate(zero).objectives[0], 0.0, 1e-12);
  EXPECT_NEAR(make_test_problem("ackley", 5)->evaluate(zero).objectives[0], 0.0, 1e-12);
  std::vector<double> x(10, 0.0);
  x[0] = 0.25;
  const Evaluation z1 = make_test_problem("zdt1", 10)->evaluate(x);
  EXPECT_DOUBLE_EQ(z1.objectives[1], 0.5);
  EXPECT_DOUBLE_EQ(make_test_problem("zdt2", 10)->evaluate(x).objectives[1], 1.0 - 0.0625);
  EXPECT_NEAR(make_test_problem("zdt4", 10)->evaluate(x).objectives[1], 0.5, 1e-12);  // g = 1 at 0
  const Evaluation z6 = make_test_problem("zdt6", 10)->evaluate(x);  // sin(1.5 pi)^6 = 1
  EXPECT_DOUBLE_EQ(z6.objectives[0], 1.0 - std::exp(-1.0));
  EXPECT_DOUBLE_EQ(z6.objectives[1], 1.0 - z6.objectives[0] * z6.objectives[0]);
  EXPECT_EQ(make_test_problem("zdt4", 10)->lower_bounds()[1], -5.0);
  EXPECT_EQ(make_test_problem("zdt4", 10)->lower_bounds()[0], 0.0);
  const Evaluation d2 = make_test_problem("dtlz2", 12)->evaluate(std::vector<double>(12, 0.5));
  EXPECT_NEAR(d2.objectives[0], 0.5, 1e-15);
  EXPECT_NEAR(d2.objectives[1], 0.5, 1e-15);
  EXPECT_NEAR(d2.objectives[2], std::sqrt(0.5), 1e-15);
  EXPECT_EQ(make_test_problem("nonesuch", 5), nullptr);
  // Every single-objective problem is 0 at its minimiser and positive 1 % of the box away.
  for (const std::string& name : single_objective_test_problems()) {
    for (std::size_t n : {2, 10, 30}) {
      const auto p = make_test_problem(name, n);
      std::vector<double> at = test_problem_minimiser(name, n);
      EXPECT_NEAR(p->evaluate(at).objectives[0], 0.0, 1e-9) << name << " n " << n;
      at[0] += 0.01 * (p->upper_bounds()[0] - p->lower_bounds()[0]);
      EXPECT_GT(p->evaluate(at).objectives[0], 1e-6) << name << " n " << n;
    }
  }
}

TEST(DifferentialEvolution, FeasibilityRules) {
  Evaluation a, b;
  a.objectives = {5.0};
  a.constraints = {-1.0};
  b.objectives = {1.0};
  b.constraints = {0.2};
  EXPECT_TRUE(better(a, b));   // feasible beats infeasible
  b.constraints = {-0.1};
  EXPECT_TRUE(better(b, a));   // both feasible: objective
  a.constraints = {0.5};
  b.constraints = {0.3};
  EXPECT_TRUE(better(b, a));   // both infeasible: violation
}

// Every strategy x crossover solves the 5-D sphere to 1e-8 within 300 generations of 40
// (12,000 evaluations), seeds 1-3.
TEST(DifferentialEvolution, EveryStrategyAndCrossoverSolvesSphere) {
  const auto sphere = make_test_problem("sphere", 5);
  BatchEvaluator eval(*sphere, 1);
  for (Strategy st : {Strategy::kRand1, Strategy::kBest1, Strategy::kCurrentToBest1, Strategy::kRand2}) {
    for (Crossover cx : {Crossover::kBinomial, Crossover::kExponential}) {
      for (std::uint64_t seed : {1, 2, 3}) {
        DeSettings s;
        s.algorithm = Algorithm::kClassic;
        s.strategy = st;
        s.crossover = cx;
        s.population = 40;
        s.max_generations = 300;
        s.seed = seed;
        DifferentialEvolution de(*sphere, s);
        const DeState r = de.run(eval);
        EXPECT_LT(best_objective(de, r), 1e-8)
            << "strategy " << static_cast<int>(st) << " crossover " << static_cast<int>(cx)
            << " seed " << seed;
      }
    }
  }
}

// jDE rand/1/bin, 10-D, 50 individuals, median of 5 seeds: Rosenbrock < 1e-3 in 150,000
// evaluations; Rastrigin < 1 and Ackley < 1e-6 in 40,000 (printed).
TEST(DifferentialEvolution, ConvergesOnMultimodalProblemsWithinBudget) {
  struct Case {
    const char* name;
    long long budget;
    double limit;
  };
  const Case cases[] = {{"rosenbrock", 150000, 1e-3}, {"rastrigin", 40000, 1.0}, {"ackley", 40000, 1e-6}};
  for (const auto& [name, budget, limit] : cases) {
    const auto p = make_test_problem(name, 10);
    BatchEvaluator eval(*p, 2);
    std::vector<double> results;
    for (std::uint64_t seed = 1; seed <= 5; ++seed) {
      DeSettings s;
      s.algorithm = Algorithm::kClassic;
      s.population = 50;
      s.max_generations = 100000;
      s.max_evaluations = budget;
      s.seed = seed;
      DifferentialEvolution de(*p, s);
      const DeState r = de.run(eval);
      EXPECT_EQ(r.stop_reason, "budget");
      EXPECT_LE(r.evaluations, budget);
      results.push_back(best_objective(de, r));
    }
    std::printf("%s: median best %.3e\n", name, median(results));
    EXPECT_LT(median(results), limit) << name;
  }
}

// Every algorithm, for the tests that hold for all of them.
constexpr Algorithm kAlgorithms[] = {Algorithm::kJso, Algorithm::kLshade, Algorithm::kLshadeNlpsr,
                                     Algorithm::kClassic};
// The success-history algorithms.
constexpr Algorithm kShrinking[] = {Algorithm::kJso, Algorithm::kLshade, Algorithm::kLshadeNlpsr};

// jSO and L-SHADE: after every generation the population has the size of the linear
// reduction [5, eq. 7] (L-SHADE-NLPSR: the non-linear one [9]) for the evaluations spent,
// never grows, and ends at 4 members within the budget; the archive holds at most r_arc times
// the population; the memories stay valid.
TEST(DifferentialEvolution, SuccessHistoryShrinksThePopulationOverTheBudget) {
  const auto p = make_test_problem("rastrigin", 10);
  BatchEvaluator eval(*p, 1);
  for (Algorithm algorithm : kShrinking) {
    DeSettings s;
    s.algorithm = algorithm;
    s.max_evaluations = 20000;
    DifferentialEvolution de(*p, s);
    // 25 ln 10 sqrt 10 = 182 and 18 x 10 = 180, cut to 20000 / 300 (the non-linear
    // reduction: 20000 / 223)
    const bool nonlinear = algorithm == Algorithm::kLshadeNlpsr;
    EXPECT_EQ(de.population_size(), nonlinear ? 90 : 67);
    // The reduction's curve at a quarter of the budget: 67 - 63 / 4 = 51.25, and
    // 90 - 86 x 0.25^0.75 = 59.6.
    EXPECT_EQ(de.population_after(5000), nonlinear ? 60 : 51);
    DeState st = de.initialise(eval);
    ASSERT_EQ(de.check_state(st), "");
    std::size_t size = st.population.size();
    while (st.stop_reason.empty()) {
      de.step(st, eval);
      ASSERT_EQ(st.population.size(), static_cast<std::size_t>(de.population_after(st.evaluations)));
      ASSERT_LE(st.population.size(), size);
      size = st.population.size();
      ASSERT_EQ(de.check_state(st), "")
          << algorithm_title(algorithm) << " generation " << st.generation;
    }
    EXPECT_EQ(st.stop_reason, "budget");
    EXPECT_LE(st.evaluations, 20000);
    EXPECT_GT(st.evaluations, 20000 - DifferentialEvolution::kMinPopulation - 1);
    EXPECT_EQ(st.population.size(), 4u);
  }
}

// jSO and L-SHADE at 10,000 evaluations per variable (the CEC budget), 10-D, median of 3
// seeds (printed): the unimodal, ill-conditioned and smooth multimodal problems to 1e-8,
// Griewank below 0.05, Rosenbrock below 1, Rastrigin below 3 and rotated below 5 (each
// missed well costs about 1), Schwefel below 120 (one missed well costs 118).
TEST(DifferentialEvolution, SuccessHistorySolvesTheBenchmarkSet) {
  struct Case {
    const char* name;
    double limit;
  };
  const Case cases[] = {{"sphere", 1e-8},   {"ellipsoid", 1e-8},         {"zakharov", 1e-8},
                        {"rotated_ellipsoid", 1e-8}, {"ackley", 1e-8}, {"griewank", 0.05},
                        {"rosenbrock", 1.0}, {"rastrigin", 3.0},         {"rotated_rastrigin", 5.0},
                        {"schwefel", 120.0}, {"levy", 1e-8},             {"rotated_ackley", 1e-8}};
  for (Algorithm algorithm : kShrinking) {
    for (const auto& [name, limit] : cases) {
      const auto p = make_test_problem(name, 10);
      BatchEvaluator eval(*p, 1);
      std::vector<double> results;
      for (std::uint64_t seed = 1; seed <= 3; ++seed) {
        DeSettings s;
        s.algorithm = algorithm;
        s.max_evaluations = 100000;
        s.seed = seed;
        DifferentialEvolution de(*p, s);
        results.push_back(best_objective(de, de.run(eval)));
      }
      std::printf("%s %s: median best %.3e\n", algorithm_title(algorithm), name, median(results));
      EXPECT_LT(median(results), limit) << algorithm_title(algorithm) << " " << name;
    }
  }
}

// A problem that records any evaluation outside its bounds, and fails (throws) on a region.
class Watchful : public Problem {
 public:
  std::size_t dimension() const override { return 3; }
  std::vector<double> lower_bounds() const override { return {-1, 0, 2}; }
  std::vector<double> upper_bounds() const override { return {1, 0.5, 3}; }
  std::string name() const override { return "watchful"; }
  Evaluation evaluate(const std::vector<double>& x) const override {
    for (std::size_t j = 0; j < 3; ++j)
      if (x[j] < lower_bounds()[j] || x[j] > upper_bounds()[j]) ++outside;
    if (x[0] > 0.8) throw std::runtime_error("no convergence");
    Evaluation e;
    e.objectives = {std::pow(x[0] - 0.9, 2) + std::pow(x[1] - 0.6, 2) + std::pow(x[2] - 3.5, 2)};
    return e;
  }
  mutable std::atomic<int> outside{0};
};

// Optima beyond the bounds pull trials outside: they are brought back in (halfway to the
// bound, so the bound is approached geometrically: 1e-6 after 150 generations); evaluations
// that throw are recorded as failed with the reason, and lose to any working design.
TEST(DifferentialEvolution, KeepsTrialsInsideBoundsAndSurvivesFailures) {
  for (Algorithm algorithm : kAlgorithms) {
    Watchful p;
    BatchEvaluator eval(p, 2);
    DeSettings s;
    s.algorithm = algorithm;
    s.population = 20;
    s.max_generations = 150;
    DifferentialEvolution de(p, s);
    DeState st = de.initialise(eval);
    int failures = 0;
    while (st.stop_reason.empty()) {
      GenerationRecord rec;
      de.step(st, eval, &rec);
      for (const Evaluation& e : rec.evaluations) {
        if (!e.ok) {
          ++failures;
          EXPECT_EQ(e.failure, "no convergence");
        }
      }
    }
    EXPECT_EQ(p.outside.load(), 0) << algorithm_title(algorithm);
    EXPECT_GT(failures, 0) << algorithm_title(algorithm);
    const Individual& best = st.population[de.best_index(st)];
    EXPECT_TRUE(best.evaluation.ok);
    EXPECT_NEAR(best.x[0], 0.8, 1e-3) << algorithm_title(algorithm);
    EXPECT_NEAR(best.x[1], 0.5, 1e-6) << algorithm_title(algorithm);
    EXPECT_NEAR(best.x[2], 3.0, 1e-6) << algorithm_title(algorithm);
  }
}

// Constrained single objective (Deb's constr, x1 alone): the feasibility rules find 7/18,
// with every algorithm.
TEST(DifferentialEvolution, FeasibilityRulesFindTheConstrainedOptimum) {
  const auto p = make_test_problem("constr1", 2);
  BatchEvaluator eval(*p, 1);
  for (Algorithm algorithm : kAlgorithms) {
    DeSettings s;
    s.algorithm = algorithm;
    s.population = 30;
    s.max_generations = 200;
    DifferentialEvolution de(*p, s);
    const DeState r = de.run(eval);
    const Individual& best = r.population[de.best_index(r)];
    EXPECT_TRUE(best.evaluation.feasible()) << algorithm_title(algorithm);
    EXPECT_NEAR(best.evaluation.objectives[0], 7.0 / 18.0, 1e-6) << algorithm_title(algorithm);
  }
}

// Bit-identical populations (members, F, CR, archive, memories) for 1, 2 and 4 threads:
// every algorithm on Rastrigin, GDE3 and DEMO on ZDT1, DEMO on DTLZ2.
TEST(DifferentialEvolution, IdenticalForAnyThreadCount) {
  struct Case {
    const char* problem;
    Algorithm algorithm;
  };
  const Case cases[] = {{"rastrigin", Algorithm::kJso},
                        {"rastrigin", Algorithm::kLshade},
                        {"rastrigin", Algorithm::kLshadeNlpsr},
                        {"rastrigin", Algorithm::kClassic},
                        {"zdt1", Algorithm::kClassic},
                        {"zdt1", Algorithm::kDemo},
                        {"dtlz2", Algorithm::kDemo}};
  for (const auto& [name, algorithm] : cases) {
    const auto p = make_test_problem(name, 6);
    DeSettings s;
    s.algorithm = algorithm;
    s.population = 24;
    s.max_generations = 40;
    s.seed = 99;
    DifferentialEvolution de(*p, s);
    const DeState one = de.run(BatchEvaluator(*p, 1));
    for (int threads : {2, 4}) {
      const DeState many = de.run(BatchEvaluator(*p, threads));
      ASSERT_EQ(one.population.size(), many.population.size());
      for (std::size_t i = 0; i < one.population.size(); ++i) {
        EXPECT_EQ(one.population[i].x, many.population[i].x) << name << " threads " << threads;
        EXPECT_EQ(one.population[i].evaluation.objectives, many.population[i].evaluation.objectives);
        EXPECT_EQ(one.population[i].f, many.population[i].f);
        EXPECT_EQ(one.population[i].cr, many.population[i].cr);
      }
      ASSERT_EQ(one.archive.size(), many.archive.size());
      for (std::size_t i = 0; i < one.archive.size(); ++i) EXPECT_EQ(one.archive[i].x, many.archive[i].x);
      EXPECT_EQ(one.memory_f, many.memory_f);
      EXPECT_EQ(one.memory_cr, many.memory_cr);
      EXPECT_EQ(one.memory_slot, many.memory_slot);
    }
  }
}

// Stopping half-way and continuing from the state (what a checkpoint holds) gives the
// uninterrupted run, for every algorithm (DEMO on ZDT1).
TEST(DifferentialEvolution, ContinuedRunEqualsUninterruptedRun) {
  for (Algorithm algorithm : {Algorithm::kJso, Algorithm::kLshade, Algorithm::kLshadeNlpsr,
                              Algorithm::kClassic, Algorithm::kDemo}) {
    const auto p = make_test_problem(algorithm == Algorithm::kDemo ? "zdt1" : "ackley", 4);
    BatchEvaluator eval(*p, 2);
    DeSettings s;
    s.algorithm = algorithm;
    s.population = 20;
    s.max_evaluations = 620;  // 30 generations of classic DE
    s.max_generations = 0;
    DifferentialEvolution full(*p, s);
    const DeState uninterrupted = full.run(eval);
    DeState copy = full.initialise(eval);
    for (int g = 0; g < 15; ++g) full.step(copy, eval);
    const DeState saved = copy;
    copy = saved;
    while (copy.stop_reason.empty()) full.step(copy, eval);
    ASSERT_EQ(copy.generation, uninterrupted.generation) << algorithm_title(algorithm);
    ASSERT_EQ(copy.population.size(), uninterrupted.population.size());
    for (std::size_t i = 0; i < copy.population.size(); ++i) {
      EXPECT_EQ(copy.population[i].x, uninterrupted.population[i].x) << algorithm_title(algorithm);
      EXPECT_EQ(copy.population[i].cr, uninterrupted.population[i].cr);
    }
    ASSERT_EQ(copy.archive.size(), uninterrupted.archive.size());
    for (std::size_t i = 0; i < copy.archive.size(); ++i) EXPECT_EQ(copy.archive[i].x, uninterrupted.archive[i].x);
    EXPECT_EQ(copy.memory_f, uninterrupted.memory_f);
    EXPECT_EQ(copy.evaluations, uninterrupted.evaluations);
    EXPECT_EQ(full.check_state(copy), "") << algorithm_title(algorithm);
  }
}

// A Pareto run of `algorithm`: 100 individuals, 250 generations, seed 1, 2 threads.
DeState run_pareto(const Problem& p, Algorithm algorithm) {
  DeSettings s;
  s.algorithm = algorithm;
  s.population = 100;
  s.max_generations = 250;
  return DifferentialEvolution(p, s).run(BatchEvaluator(p, 2));
}

// GDE3 (jDE rand/1/bin), 10 variables, 100 individuals, 250 generations: the archive's
// hypervolume reaches 99 % of the true front's on ZDT1, ZDT2 and ZDT3 (seed 1; printed).
TEST(DifferentialEvolution, Gde3ReachesTheZdtFronts) {
  for (const char* name : {"zdt1", "zdt2", "zdt3"}) {
    const auto p = make_test_problem(name, 10);
    const DeState r = run_pareto(*p, Algorithm::kClassic);
    std::vector<std::vector<double>> pts;
    for (const Individual& ind : r.archive) pts.push_back(ind.evaluation.objectives);
    const double hv = hypervolume(pts, {1.1, 1.1}), ref = true_front_hypervolume(name, 1.1);
    std::printf("%s: archive %zu points, hypervolume %.5f of %.5f (%.2f %%)\n", name, pts.size(), hv,
                ref, 100.0 * hv / ref);
    EXPECT_GT(hv / ref, 0.99) << name;
    EXPECT_LE(hv / ref, 1.0 + 1e-9) << name;
  }
}

// DEMO (jDE rand/1/bin, hypervolume truncation, projection onto the bounds), 100 individuals,
// 250 generations, seed 1: the final population's first front holds at least 95 distinct points
// (no collapse) and reaches 99 % of the true front's hypervolume on ZDT1, 2, 3, 4 and 6 (10
// variables; ZDT4 behind its 21^9 local fronts) and 93 % on three-objective DTLZ2 (12 variables,
// where 100 points cannot cover much more: NSGA-II reaches 87-89 %, results/de_comparison/).
TEST(DifferentialEvolution, DemoReachesTheFronts) {
  struct Case {
    const char* name;
    std::size_t dimension;
    double fraction;
  };
  for (const auto& [name, dimension, fraction] :
       {Case{"zdt1", 10, 0.99}, Case{"zdt2", 10, 0.99}, Case{"zdt3", 10, 0.99}, Case{"zdt4", 10, 0.99},
        Case{"zdt6", 10, 0.99}, Case{"dtlz2", 12, 0.93}}) {
    const auto p = make_test_problem(name, dimension);
    const DeState r = run_pareto(*p, Algorithm::kDemo);
    std::vector<Evaluation> evals;
    for (const Individual& ind : r.population) evals.push_back(ind.evaluation);
    const std::vector<std::vector<std::size_t>> fronts = non_dominated_fronts(evals);
    std::set<std::vector<double>> front;
    for (std::size_t i : fronts.front()) front.insert(evals[i].objectives);
    const std::vector<std::vector<double>> pts(front.begin(), front.end());
    const std::vector<double> reference(p->objectives(), 1.1);
    const double hv = hypervolume(pts, reference);
    const double truth = true_front_hypervolume(name, 1.1);
    std::printf("%s: first front %zu points, hypervolume %.5f of %.5f (%.2f %%)\n", name, pts.size(), hv, truth,
                100.0 * hv / truth);
    EXPECT_GE(pts.size(), 95u) << name;
    EXPECT_GT(hv / truth, fraction) << name;
    EXPECT_LE(hv / truth, 1.0 + 1e-9) << name;
  }
}

TEST(DifferentialEvolution, RejectsBadSettings) {
  const auto p = make_test_problem("sphere", 3);
  DeSettings s;
  s.f = 0.0;
  EXPECT_THROW(DifferentialEvolution(*p, s), std::invalid_argument);
  s = DeSettings{};
  s.population = 3;
  EXPECT_THROW(DifferentialEvolution(*p, s), std::invalid_argument);
  s = DeSettings{};
  s.cr = 1.5;
  EXPECT_THROW(DifferentialEvolution(*p, s), std::invalid_argument);
  s = DeSettings{};  // L-SHADE needs a budget to shrink its population over
  s.max_generations = 0;
  s.tolerance = 1e-6;
  EXPECT_NE(s.validate().find("max_evaluations or max_generations"), std::string::npos);
  s = DeSettings{};  // and is single-objective
  EXPECT_THROW(DifferentialEvolution(*make_test_problem("zdt1", 5), s), std::invalid_argument);
  s.algorithm = Algorithm::kDemo;  // DEMO is for several objectives
  EXPECT_THROW(DifferentialEvolution(*p, s), std::invalid_argument);
  EXPECT_NO_THROW(DifferentialEvolution(*make_test_problem("zdt1", 5), s));
  s = DeSettings{};
  s.population = 20;
  s.max_evaluations = 10;  // a budget smaller than the population
  EXPECT_THROW(DifferentialEvolution(*p, s), std::invalid_argument);
}

}  // namespace
}  // namespace flapir::opt
