// NLopt refinement: BOBYQA and COBYLA reach known optima from nearby starts, the answer stays
// inside the bounds, is never worse than the start, and failed evaluations do not stop it.
#include "flapir/opt/local_refinement.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "flapir/opt/pareto.hpp"
#include "flapir/opt/test_problems.hpp"

namespace flapir::opt {
namespace {

TEST(LocalRefinement, BobyqaSolvesRosenbrockFromNearby) {
  const auto p = make_test_problem("rosenbrock", 4);
  const std::vector<double> x0 = {0.5, 0.5, 0.5, 0.5};
  RefinementSettings s;
  s.max_evaluations = 3000;
  s.relative_tolerance = 1e-10;
  const RefinementResult r = refine(*p, x0, p->evaluate(x0), s);
  EXPECT_EQ(r.algorithm, "BOBYQA");
  EXPECT_TRUE(r.improved);
  EXPECT_LT(r.best.objectives[0], 1e-8) << r.nlopt_result;  // f(x0) = 25.75; minimum 0 at 1
  for (double v : r.x) EXPECT_NEAR(v, 1.0, 1e-3);
  EXPECT_EQ(r.evaluations, static_cast<int>(r.trace.x.size()));
  EXPECT_LE(r.evaluations, 3000);
}

TEST(LocalRefinement, CobylaReachesTheConstrainedOptimum) {
  // constr1: minimise x1 subject to x2 + 9 x1 >= 6 and -x2 + 9 x1 >= 1; optimum 7/18.
  const auto p = make_test_problem("constr1", 2);
  const std::vector<double> x0 = {0.8, 2.0};
  const Evaluation e0 = p->evaluate(x0);
  ASSERT_TRUE(e0.feasible());
  RefinementSettings s;
  s.max_evaluations = 500;
  s.relative_tolerance = 1e-10;
  const RefinementResult r = refine(*p, x0, e0, s);
  EXPECT_EQ(r.algorithm, "COBYLA");
  EXPECT_TRUE(r.best.feasible());
  EXPECT_NEAR(r.best.objectives[0], 7.0 / 18.0, 1e-6) << r.nlopt_result;
}

// NLopt runs in rounds while they gain: COBYLA on the 4-D Rosenbrock valley with a loose
// tolerance ends a round once its trust region has shrunk to the tolerance, far from the
// optimum (one round: f = 0.181 after 1,073 evaluations); the rounds after it, each from the
// best point with the full initial step, go on down the valley (measured: 15 rounds, f = 0.112
// after 1,857 evaluations).
TEST(LocalRefinement, RoundsContinueWhileTheyGain) {
  const auto p = make_test_problem("rosenbrock", 4);
  const std::vector<double> x0 = {0.5, 0.5, 0.5, 0.5};
  RefinementSettings s;
  s.algorithm = LocalAlgorithm::kCobyla;
  s.max_evaluations = 5000;
  s.relative_tolerance = 1e-3;
  const RefinementResult r = refine(*p, x0, p->evaluate(x0), s);
  EXPECT_GT(r.rounds, 1);
  EXPECT_LT(r.best.objectives[0], 0.15);
  EXPECT_LE(r.evaluations, 5000);
  EXPECT_EQ(r.evaluations, static_cast<int>(r.trace.x.size()));
}

// Sphere with its minimum outside the box at x = -6: the answer is the bound itself.
class ShiftedSphere : public Problem {
 public:
  std::size_t dimension() const override { return 2; }
  std::vector<double> lower_bounds() const override { return {-5.0, -5.0}; }
  std::vector<double> upper_bounds() const override { return {5.0, 5.0}; }
  std::vector<bool> integer_variables() const override { return {false, true}; }
  Evaluation evaluate(const std::vector<double>& x) const override {
    if (x[0] > 4.0) throw std::runtime_error("solver diverged");  // a failing region
    Evaluation e;
    e.objectives = {(x[0] + 6.0) * (x[0] + 6.0) + (x[1] - 0.3) * (x[1] - 0.3)};
    return e;
  }
  std::string name() const override { return "shifted sphere"; }
};

TEST(LocalRefinement, StaysInsideBoundsAndKeepsIntegersFixed) {
  const ShiftedSphere p;
  const std::vector<double> x0 = {4.5, 2.0};  // starts in the failing region
  const Evaluation e0 = evaluate_safely(p, x0);
  ASSERT_FALSE(e0.ok);
  RefinementSettings s;
  s.max_evaluations = 400;
  s.initial_step = 0.2;
  const RefinementResult r = refine(p, x0, e0, s);
  EXPECT_TRUE(r.improved);
  EXPECT_TRUE(r.best.ok);
  EXPECT_GE(r.x[0], -5.0);
  EXPECT_NEAR(r.x[0], -5.0, 1e-6);
  EXPECT_EQ(r.x[1], 2.0);  // integer variable untouched
  for (const std::vector<double>& x : r.trace.x) {
    EXPECT_GE(x[0], -5.0);
    EXPECT_LE(x[0], 5.0);
  }
}

TEST(LocalRefinement, NeverReturnsWorseThanTheStart) {
  const auto p = make_test_problem("rastrigin", 3);
  const std::vector<double> x0 = {0.0, 0.0, 0.0};  // the global minimum
  RefinementSettings s;
  s.max_evaluations = 50;
  const RefinementResult r = refine(*p, x0, p->evaluate(x0), s);
  EXPECT_FALSE(r.improved);
  EXPECT_EQ(r.best.objectives[0], 0.0);
  EXPECT_EQ(r.x, x0);
}

// Epsilon constraint on ZDT1 (3 variables) from (0.5, 0.02, 0.02), behind the front (g = 1.18):
// minimising f1 with f2 held at its value 0.41189 leads to the front (g = 1) where
// 1 - sqrt(f1) = f2, f1 = (1 - 0.41189)^2 = 0.34587; the result dominates the start, keeps f2
// at or below its bound exactly (the best point by the feasibility rules), and the trace holds
// both objectives of every evaluation.
TEST(LocalRefinement, EpsilonConstraintMovesAParetoPointOntoTheFront) {
  const auto zdt = make_test_problem("zdt1", 3);
  const std::vector<double> x0 = {0.5, 0.02, 0.02};
  const Evaluation start = zdt->evaluate(x0);
  EpsilonConstraint held;
  held.bounds = start.objectives;
  RefinementSettings s;
  s.algorithm = LocalAlgorithm::kBobyqa;  // ignored: the held objectives need COBYLA
  const RefinementResult r = refine(*zdt, x0, start, s, nullptr, &held);
  EXPECT_EQ(r.algorithm, "COBYLA");
  ASSERT_TRUE(r.improved) << r.nlopt_result << " after " << r.evaluations;
  const double target = std::pow(1.0 - start.objectives[1], 2);
  std::printf("f1 %.6f -> %.6f (front %.6f), f2 %.6f -> %.6f, %d evaluations\n", start.objectives[0],
              r.best.objectives[0], target, start.objectives[1], r.best.objectives[1], r.evaluations);
  EXPECT_NEAR(r.best.objectives[0], target, 2e-3);
  EXPECT_LE(r.best.objectives[1], start.objectives[1]);
  EXPECT_TRUE(dominates(r.best, start));
  ASSERT_EQ(r.trace.evaluations.size(), static_cast<std::size_t>(r.evaluations));
  for (const Evaluation& e : r.trace.evaluations) EXPECT_EQ(e.objectives.size(), 2u);
  // The scalarised view: objective 0 alone, the held objective as the last constraint.
  const Evaluation v = scalarised(start, held);
  ASSERT_EQ(v.objectives.size(), 1u);
  ASSERT_EQ(v.constraints.size(), 1u);
  EXPECT_EQ(v.constraints[0], 0.0);
}

TEST(LocalRefinement, RefusesSeveralObjectivesAndBadSettings) {
  const auto zdt = make_test_problem("zdt1", 3);
  const std::vector<double> x0 = {0.5, 0.5, 0.5};
  EXPECT_THROW(refine(*zdt, x0, zdt->evaluate(x0), {}), std::invalid_argument);
  EpsilonConstraint wrong;
  wrong.bounds = {1.0};  // one bound for two objectives
  EXPECT_THROW(refine(*zdt, x0, zdt->evaluate(x0), {}, nullptr, &wrong), std::invalid_argument);
  const auto sphere = make_test_problem("sphere", 2);
  RefinementSettings bad;
  bad.max_evaluations = 0;
  EXPECT_THROW(refine(*sphere, {1, 1}, sphere->evaluate({1, 1}), bad), std::invalid_argument);
}

}  // namespace
}  // namespace flapir::opt
