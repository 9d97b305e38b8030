// Analytic benchmark problems with known optima, for tests and benchmarks.
//
// References
//  [1] K. Deb, Multi-Objective Optimization Using Evolutionary Algorithms, Wiley 2001.
//  [2] E. Zitzler, K. Deb, L. Thiele, "Comparison of multiobjective evolutionary algorithms:
//      empirical results", Evolutionary Computation 8(2), 2000 (ZDT1-ZDT6).
//  [3] K. Deb, L. Thiele, M. Laumanns, E. Zitzler, "Scalable test problems for evolutionary
//      multiobjective optimization", in Evolutionary Multiobjective Optimization, Springer
//      2005 (DTLZ2).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "flapir/opt/problem.hpp"

namespace flapir::opt {

// Single-objective problems, minimum 0 (of different character: unimodal, ill-conditioned,
// multimodal, deceptive, non-separable):
//  sphere      sum x_i^2 on [-5.12, 5.12]^n, at 0
//  ellipsoid   sum 10^(6 (i-1)/(n-1)) x_i^2 on [-5.12, 5.12]^n, at 0 (condition number 1e6)
//  rosenbrock  sum 100 (x_{i+1} - x_i^2)^2 + (1 - x_i)^2 on [-5, 10]^n, at 1
//  rastrigin   10 n + sum x_i^2 - 10 cos(2 pi x_i) on [-5.12, 5.12]^n, at 0
//  ackley      -20 exp(-0.2 sqrt(mean x^2)) - exp(mean cos 2 pi x) + 20 + e on [-32.768, 32.768]^n, at 0
//  griewank    sum x_i^2 / 4000 - prod cos(x_i / sqrt(i)) + 1 on [-600, 600]^n, at 0
//  schwefel    418.9829 n - sum x_i sin(sqrt |x_i|) on [-500, 500]^n, at 420.9687 (deceptive:
//              the next-best minima are far from it, near the opposite corners)
//  levy        Levy's function on [-10, 10]^n, at 1
//  zakharov    sum x_i^2 + (sum i x_i / 2)^2 + (sum i x_i / 2)^4 on [-5, 10]^n, at 0
//  rotated_ellipsoid, rotated_rastrigin, rotated_ackley: f(R (x - o)) with a fixed random
//              orthogonal R and shift o per dimension (non-separable; minimum at x = o)
// Two-objective ZDT problems [2], front at x_2..n = 0 (g = 1):
//  ZDT1 on [0, 1]^n, f2 = 1 - sqrt(f1) (convex); ZDT2, f2 = 1 - f1^2 (concave); ZDT3,
//  f2 = 1 - sqrt(f1) - f1 sin(10 pi f1) (five disconnected pieces); ZDT4, x_1 in [0, 1] and
//  x_2..n in [-5, 5], ZDT1's front behind 21^(n-1) local fronts (g Rastrigin-like); ZDT6 on
//  [0, 1]^n, f1 = 1 - exp(-4 x_1) sin^6(6 pi x_1), f2 = 1 - f1^2, g = 1 + 9 (mean x_2..n)^0.25
//  (non-uniform density along the front and towards it).
// Three-objective DTLZ2 on [0, 1]^n [3], n >= 3: front the unit sphere's positive octant at
//  x_3..n = 0.5.
// A constrained problem (Deb [1], "constr"): minimise (x1, (1 + x2) / x1) on
// [0.1, 1] x [0, 5] with x2 + 9 x1 >= 6 and -x2 + 9 x1 >= 1; "constr1" minimises x1 alone
// under the same constraints (minimum 7/18 at x2 = 2.5).
// Returns nullptr for an unknown name. `dimension` >= 2.
std::unique_ptr<Problem> make_test_problem(const std::string& name, std::size_t dimension);

// Where a single-objective problem's minimum (0) is (empty for another name).
std::vector<double> test_problem_minimiser(const std::string& name, std::size_t dimension);

// The hypervolume of the true front of ZDT1, 2, 3, 4, 6 or DTLZ2 against `reference` (> 1) in
// every objective: ZDT's sampled at 10,001 points along x_1 (the rest at the front's values),
// DTLZ2's exact, reference^3 - pi / 6. NaN for another name.
double true_front_hypervolume(const std::string& name, double reference);

// The single-objective names make_test_problem() accepts, in the order above.
std::vector<std::string> single_objective_test_problems();

}  // namespace flapir::opt
