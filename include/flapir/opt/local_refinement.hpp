// Local refinement of a design with NLopt's derivative-free algorithms: BOBYQA (Powell 2009)
// for bound constraints only, COBYLA (Powell 1994) when the problem has constraints.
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

struct RefinementResult {
  std::vector<double> start_x, x;  // where it started, the best point found (inside bounds)
  Evaluation start, best;          // their evaluations
  int evaluations = 0;             // evaluations spent
  std::string algorithm;           // "BOBYQA" or "COBYLA"
  std::string nlopt_result;        // NLopt's stop reason, e.g. "XTOL_REACHED", "ROUNDOFF_LIMITED"
  bool improved = false;           // better(best, start)
  bool interrupted = false;        // stopped by a stop request before NLopt ended
  GenerationRecord trace;          // every evaluation made, in order (not checkpointed)
};

// Refines the single-objective design `x` (evaluated as `start`) of `problem`. Integer
// variables stay fixed. Failed evaluations count as infeasible. Never throws for NLopt's own
// failures (they end the refinement with the best point so far); throws std::invalid_argument
// when the problem has more than one objective or the settings are invalid. When
// `stop_requested` is given and becomes non-zero, no further evaluation starts: NLopt is
// force-stopped and the result (the best point so far) has `interrupted` set.
RefinementResult refine(const Problem& problem, const std::vector<double>& x,
                        const Evaluation& start, const RefinementSettings& settings,
                        const std::atomic<int>* stop_requested = nullptr);

}  // namespace flapir::opt
