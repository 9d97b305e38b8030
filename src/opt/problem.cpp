// Evaluation bookkeeping shared by all problems.
#include "flapir/opt/problem.hpp"

#include <chrono>
#include <cmath>
#include <exception>
#include <limits>

#include "flapir/opt/random.hpp"

namespace flapir::opt {

double Evaluation::violation() const {
  if (!ok) return std::numeric_limits<double>::infinity();
  double v = 0.0;
  for (double g : constraints) v += g > 0.0 ? g : 0.0;
  return v;
}

Evaluation evaluate_safely(const Problem& problem, const std::vector<double>& x,
                           double* seconds) {
  const auto start = seconds ? std::chrono::steady_clock::now() : std::chrono::steady_clock::time_point{};
  Evaluation e;
  try {
    e = problem.evaluate(x);
  } catch (const std::exception& ex) {
    e = Evaluation{};
    e.ok = false;
    e.failure = ex.what();
  } catch (...) {
    e = Evaluation{};
    e.ok = false;
    e.failure = "unknown exception";
  }
  if (e.ok) {
    if (e.objectives.size() != problem.objectives() || e.constraints.size() != problem.constraints()) {
      e.ok = false;
      e.failure = "evaluation returned the wrong number of objectives or constraints";
    } else {
      for (double v : e.objectives)
        if (!std::isfinite(v)) { e.ok = false; e.failure = "non-finite objective"; }
      for (double v : e.constraints)
        if (!std::isfinite(v)) { e.ok = false; e.failure = "non-finite constraint"; }
    }
  }
  if (!e.ok) {
    e.objectives.assign(problem.objectives(), std::numeric_limits<double>::infinity());
    e.constraints.assign(problem.constraints(), std::numeric_limits<double>::infinity());
  }
  if (seconds)
    *seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return e;
}

double Random::normal() {
  double u1 = uniform();
  while (u1 <= 0.0) u1 = uniform();
  const double u2 = uniform();
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * 3.141592653589793 * u2);
}

}  // namespace flapir::opt
