// NLopt local refinement (see local_refinement.hpp).
#include "flapir/opt/local_refinement.hpp"

#include <nlopt.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace flapir::opt {

std::string RefinementSettings::validate() const {
  if (max_evaluations <= 0) return "max_evaluations must be positive";
  if (max_evaluations > 1000000) return "max_evaluations must be at most 1000000 (every one is logged)";
  if (!(relative_tolerance >= 0.0 && std::isfinite(relative_tolerance)))
    return "relative_tolerance must be a finite number >= 0";
  if (!(initial_step > 0.0 && initial_step <= 0.5)) return "initial_step must lie in (0, 0.5]";
  return "";
}

Evaluation scalarised(const Evaluation& e, const EpsilonConstraint& eps) {
  Evaluation s;
  s.ok = e.ok;
  s.failure = e.failure;
  if (!e.ok) return s;
  s.objectives = {e.objectives[eps.objective]};
  s.constraints = e.constraints;
  for (std::size_t j = 0; j < e.objectives.size(); ++j)
    if (j != eps.objective) s.constraints.push_back(e.objectives[j] - eps.bounds[j]);
  return s;
}

namespace {

const char* result_name(nlopt::result r) {
  switch (r) {
    case nlopt::SUCCESS: return "SUCCESS";
    case nlopt::STOPVAL_REACHED: return "STOPVAL_REACHED";
    case nlopt::FTOL_REACHED: return "FTOL_REACHED";
    case nlopt::XTOL_REACHED: return "XTOL_REACHED";
    case nlopt::MAXEVAL_REACHED: return "MAXEVAL_REACHED";
    case nlopt::MAXTIME_REACHED: return "MAXTIME_REACHED";
    case nlopt::ROUNDOFF_LIMITED: return "ROUNDOFF_LIMITED";
    case nlopt::FORCED_STOP: return "FORCED_STOP";
    default: return "FAILURE";
  }
}

// The refinement's working state: NLopt sees the free (non-integer) variables scaled to
// [0, 1]; every evaluation goes through here, which keeps the best point by the feasibility
// rules and caches the last one (COBYLA asks for the objective and the constraints of one
// point in two calls). With an epsilon constraint NLopt sees the scalarised evaluation, the
// trace and the best point keep the problem's own; the best is chosen on the scalarised one.
struct Context {
  explicit Context(const Problem& p, const std::vector<double>& x0)
      : problem(p), lo(p.lower_bounds()), hi(p.upper_bounds()), x(x0) {}

  const Problem& problem;
  const std::atomic<int>* stop_requested = nullptr;
  const EpsilonConstraint* epsilon = nullptr;
  std::vector<double> margin;  // COBYLA: how far inside its bound NLopt is asked to keep each constraint
  std::vector<double> lo, hi, x;  // x: full design vector of the current point
  std::vector<std::size_t> free;
  bool penalise = false;  // BOBYQA with constraints: objective + kPenalty * violation
  double failed_objective = 0.0;
  GenerationRecord trace;  // every evaluation, in order
  std::vector<double> cached_z;
  Evaluation cached;  // as NLopt sees it (scalarised with an epsilon constraint)
  std::vector<double> best_x;
  Evaluation best;  // the problem's own evaluation

  Evaluation seen(const Evaluation& e) const { return epsilon ? scalarised(e, *epsilon) : e; }

  const Evaluation& at(const double* z) {
    const std::size_t n = free.size();
    if (cached_z.size() == n && std::equal(z, z + n, cached_z.begin())) return cached;
    // Caught by NLopt's C++ wrapper, which force-stops the algorithm and rethrows it.
    if (stop_requested && stop_requested->load() != 0) throw nlopt::forced_stop();
    cached_z.assign(z, z + n);
    for (std::size_t k = 0; k < n; ++k) {
      const std::size_t i = free[k];
      // Clip: NLopt may step a rounding error outside [0, 1].
      x[i] = std::clamp(lo[i] + std::clamp(z[k], 0.0, 1.0) * (hi[i] - lo[i]), lo[i], hi[i]);
    }
    double seconds = 0.0;
    Evaluation e = evaluate_safely(problem, x, &seconds);
    cached = seen(e);
    trace.seconds.push_back(seconds);
    trace.x.push_back(x);
    if (better(cached, seen(best))) {
      best = e;
      best_x = x;
    }
    trace.evaluations.push_back(std::move(e));
    return cached;
  }
};

constexpr double kPenalty = 1e3;
// COBYLA is asked to keep each constraint this far (relative to its value at the start, at
// least 1) inside its bound: it walks along an active constraint with small violations, which
// the feasibility rules reject against a feasible start, so without a margin a start on a
// bound (an epsilon constraint's always is) is never improved.
constexpr double kConstraintMargin = 1e-6;

double objective(unsigned n, const double* z, double* grad, void* data) {
  (void)n;
  (void)grad;  // derivative-free algorithms only
  auto& c = *static_cast<Context*>(data);
  const Evaluation& e = c.at(z);
  if (!e.ok) return c.failed_objective;
  return c.penalise ? e.objectives[0] + kPenalty * e.violation() : e.objectives[0];
}

void constraints(unsigned m, double* result, unsigned n, const double* z, double* grad,
                 void* data) {
  (void)n;
  (void)grad;
  auto& c = *static_cast<Context*>(data);
  const Evaluation& e = c.at(z);
  for (unsigned j = 0; j < m; ++j) result[j] = e.ok ? e.constraints[j] + c.margin[j] : 1.0;
}

}  // namespace

RefinementResult refine(const Problem& problem, const std::vector<double>& x,
                        const Evaluation& start, const RefinementSettings& settings,
                        const std::atomic<int>* stop_requested, const EpsilonConstraint* epsilon) {
  const std::size_t m = problem.objectives();
  if (m != 1 && !epsilon)
    throw std::invalid_argument("local refinement of several objectives needs an epsilon constraint");
  if (epsilon && (epsilon->objective >= m || epsilon->bounds.size() != m))
    throw std::invalid_argument("epsilon constraint: objective index or bound count does not match the problem");
  if (const std::string error = settings.validate(); !error.empty())
    throw std::invalid_argument("refinement: " + error);

  Context c(problem, x);
  c.stop_requested = stop_requested;
  c.epsilon = epsilon;
  const std::vector<bool> integer = problem.integer_variables();
  for (std::size_t i = 0; i < x.size(); ++i)
    if (!integer[i]) c.free.push_back(i);
  c.best = start;
  c.best_x = x;
  const Evaluation start_seen = c.seen(start);
  const double f0 = start.ok ? start_seen.objectives[0] : 0.0;
  c.failed_objective = f0 + kPenalty * (1.0 + std::abs(f0));

  const std::size_t constraint_count = problem.constraints() + (epsilon ? m - 1 : 0);
  for (std::size_t j = 0; j < constraint_count; ++j)
    c.margin.push_back(kConstraintMargin * std::max(1.0, start_seen.ok ? std::abs(start_seen.constraints[j]) : 0.0));
  const bool constrained = constraint_count > 0;
  const bool cobyla = settings.algorithm == LocalAlgorithm::kCobyla || epsilon ||
                      (settings.algorithm == LocalAlgorithm::kAuto && constrained);
  c.penalise = !cobyla && constrained;

  RefinementResult out;
  out.start_x = x;
  out.start = start;
  out.algorithm = cobyla ? "COBYLA" : "BOBYQA";
  const std::size_t n = c.free.size();
  if (n == 0) {
    out.x = x;
    out.best = start;
    out.nlopt_result = "NO_FREE_VARIABLES";
    return out;
  }

  // Rounds: NLopt from the best point so far, again while the budget lasts and the last round
  // gained (a trust-region method ends once its radius has shrunk to the tolerance, which on
  // a long curved ridge of active constraints happens far from its optimum; a new round
  // starts with the full initial step).
  std::vector<double> z(n);
  for (int round = 0;; ++round) {
    const Evaluation round_start = c.best;
    for (std::size_t k = 0; k < n; ++k) {
      const std::size_t i = c.free[k];
      z[k] = std::clamp((c.best_x[i] - c.lo[i]) / (c.hi[i] - c.lo[i]), 0.0, 1.0);
    }
    const int remaining = settings.max_evaluations - static_cast<int>(c.trace.x.size());
    bool stopped = false;
    try {
      nlopt::opt opt(cobyla ? nlopt::LN_COBYLA : nlopt::LN_BOBYQA, static_cast<unsigned>(n));
      opt.set_lower_bounds(std::vector<double>(n, 0.0));
      opt.set_upper_bounds(std::vector<double>(n, 1.0));
      opt.set_min_objective(objective, &c);
      if (cobyla)
        opt.add_inequality_mconstraint(constraints, &c, std::vector<double>(constraint_count, 0.0));
      opt.set_maxeval(remaining);
      opt.set_xtol_rel(settings.relative_tolerance);
      opt.set_initial_step(settings.initial_step);
      double f = 0.0;
      out.nlopt_result = result_name(opt.optimize(z, f));
    } catch (const nlopt::roundoff_limited&) {
      out.nlopt_result = "ROUNDOFF_LIMITED";
    } catch (const nlopt::forced_stop&) {
      out.nlopt_result = "FORCED_STOP";
      out.interrupted = stop_requested && stop_requested->load() != 0;
      stopped = true;
    } catch (const std::exception& e) {
      out.nlopt_result = std::string("FAILURE (") + e.what() + ")";
      stopped = true;
    }
    out.rounds = round + 1;
    const bool gained = better(c.seen(c.best), c.seen(round_start));
    if (stopped || !gained || static_cast<int>(c.trace.x.size()) >= settings.max_evaluations) break;
  }
  // Whatever NLopt returned, the answer is the best point seen.
  out.x = c.best_x;
  out.best = c.best;
  out.evaluations = static_cast<int>(c.trace.x.size());
  out.trace = std::move(c.trace);
  out.improved = better(c.seen(c.best), start_seen);
  return out;
}

}  // namespace flapir::opt
