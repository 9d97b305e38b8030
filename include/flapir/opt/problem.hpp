// The optimiser's view of a problem: a box-bounded design vector mapped to objectives (all
// minimised) and inequality constraints (satisfied when <= 0).
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace flapir::opt {

// Result of evaluating one design vector.
struct Evaluation {
  std::vector<double> objectives;   // minimised; size Problem::objectives()
  std::vector<double> constraints;  // g_i(x) <= 0 is satisfied; size Problem::constraints()
  bool ok = true;                   // false: the evaluation failed (see `failure`)
  std::string failure;              // why it failed (empty when ok)

  // Total constraint violation sum max(0, g_i); infinite for a failed evaluation.
  double violation() const;
  bool feasible() const { return violation() == 0.0; }
};

// A problem to optimise. evaluate() must be safe to call from several threads at once and
// must depend on x alone (so that results do not depend on the thread count).
class Problem {
 public:
  virtual ~Problem() = default;
  // Number of design variables (>= 1).
  virtual std::size_t dimension() const = 0;
  // Lower and upper bounds of each variable (lower[i] < upper[i]).
  virtual std::vector<double> lower_bounds() const = 0;
  virtual std::vector<double> upper_bounds() const = 0;
  // Number of objectives (>= 1) and constraints (>= 0).
  virtual std::size_t objectives() const { return 1; }
  virtual std::size_t constraints() const { return 0; }
  // Variables that only take integer values (rounded before evaluation); default none.
  virtual std::vector<bool> integer_variables() const {
    return std::vector<bool>(dimension(), false);
  }
  // Evaluates x (inside the bounds). Exceptions are caught by the optimiser and recorded as a
  // failed evaluation with their message.
  virtual Evaluation evaluate(const std::vector<double>& x) const = 0;
  virtual std::string name() const = 0;
};

// Evaluates `problem` at `x`, turning exceptions and non-finite values into a failed
// Evaluation with the reason; when `seconds` is given it receives the wall time taken. Never
// throws.
Evaluation evaluate_safely(const Problem& problem, const std::vector<double>& x,
                           double* seconds = nullptr);

}  // namespace flapir::opt
