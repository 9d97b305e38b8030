// Local refinement of a design with NLopt's derivative-free algorithms: BOBYQA (Powell 2009)
// for bound constraints only, COBYLA (Powell 1994) when the problem has constraints. With
// several objectives, the epsilon-constraint scalarisation (Haimes, Lasdon & Wismer 1971;
// Miettinen, Nonlinear Multiobjective Optimization, 1999, sec. 3.2): one objective is minimised
// with each other one held at or below a bound (COBYLA); from a Pareto point with the bounds at
// its own values, every improvement dominates the start, so the result stays on the front.
// COBYLA is asked to keep every constraint (its own and the held objectives) 1e-6 inside its
// bound (relative to the start's value, at least 1): it walks along an active constraint with
// small violations, which the feasibility rules would reject against a feasible start.
//
// NLopt traps handled here: BOBYQA may return a point a rounding error outside the bounds
// (the result is clipped), COBYLA may return its last point rather than its best, and
// roundoff_limited / forced_stop are thrown with a usable point in hand (the best point seen is
// kept by this code, by the feasibility rules of better(), whatever NLopt returns). Each call
// builds its own nlopt::opt, so calls on different threads are independent.
#pragma once

#include <atomic>
#include <string>
#include <vector>

#include "flapir/opt/differential_evolution.hpp"
#include "flapir/opt/problem.hpp"

namespace flapir::opt {

enum class LocalAlgorithm {
  kAuto,    // BOBYQA without constraints, COBYLA with
  kBobyqa,  // bounds only; constraints are added to the objective as a penalty
  kCobyla,
};

struct RefinementSettings {
  LocalAlgorithm algorithm = LocalAlgorithm::kAuto;
  int max_evaluations = 200;        // NLopt's maxeval (> 0)
  double relative_tolerance = 1e-6; // xtol_rel
  double initial_step = 0.05;       // first step as a fraction of each variable's range
  // Empty when valid, else a message naming the setting.
  std::string validate() const;
};

// Which objective an epsilon-constraint refinement minimises, and the bound on each objective
// (one per objective; the entry of `objective` itself is ignored).
struct EpsilonConstraint {
  std::size_t objective = 0;
  std::vector<double> bounds;
};

// `e` as the epsilon-constraint problem sees it: objective `eps.objective` alone, constraints
// e's own followed by f_j - bounds[j] <= 0 for every other objective j (in order).
Evaluation scalarised(const Evaluation& e, const EpsilonConstraint& eps);

struct RefinementResult {
  std::vector<double> start_x, x;  // where it started, the best point found (inside bounds)
  Evaluation start, best;          // their evaluations (every objective of the problem)
  int evaluations = 0;             // evaluations spent
  std::string algorithm;           // "BOBYQA" or "COBYLA"
  std::string nlopt_result;        // NLopt's stop reason in the last round, e.g. "XTOL_REACHED"
  int rounds = 0;                  // NLopt runs (see refine())
  bool improved = false;           // better(best, start) (epsilon-constraint: scalarised)
  bool interrupted = false;        // stopped by a stop request before NLopt ended
  GenerationRecord trace;          // every evaluation made, in order (not checkpointed)
};

// Refines design `x` (evaluated as `start`) of `problem`: its one objective, or with
// `epsilon` the epsilon-constraint problem (always by COBYLA; the best point by the
// feasibility rules on scalarised evaluations). Integer variables stay fixed. Failed
// evaluations count as infeasible. Never throws for NLopt's own failures (they end the
// refinement with the best point so far); throws std::invalid_argument when the problem has
// several objectives and no `epsilon` (or one that does not match it) or the settings are
// invalid. NLopt runs in rounds: each from the best point so far with the full initial step,
// the next one only while evaluations remain and the last one gained. When
// `stop_requested` is given and becomes non-zero, no further evaluation starts: NLopt is
// force-stopped and the result (the best point so far) has `interrupted` set.
RefinementResult refine(const Problem& problem, const std::vector<double>& x,
                        const Evaluation& start, const RefinementSettings& settings,
                        const std::atomic<int>* stop_requested = nullptr,
                        const EpsilonConstraint* epsilon = nullptr);

}  // namespace flapir::opt
