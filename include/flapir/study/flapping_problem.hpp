// The flapping-wing design problem: design variables are fields of a base Design addressed by
// path, objectives and constraints are named averaged results of FlappingMAV (model.md §4).
#pragma once

#include <limits>
#include <string>
#include <vector>

#include "flapir/physics/design.hpp"
#include "flapir/physics/flapping_mav.hpp"
#include "flapir/opt/problem.hpp"

namespace flapir::study {

// Sets the numeric field of `design` at `path`, written as in the design file, e.g.
// "frequency_hz", "flight.speed", "wings[0].geometry.root_chord",
// "wings[0].kinematics.twist.phase_deg" (the first harmonic; created when absent),
// "wings[0].kinematics.flap.harmonics[1].amplitude_deg", "simulation.elements" (integer
// settings are rounded). Returns false and sets `error` (naming the valid choices at the
// failing part) when the path does not exist.
bool set_design_value(Design& design, const std::string& path, double value,
                      std::string* error);

// The value of the numeric field at `path` in `design` (as set_design_value addresses it; an
// absent harmonic reads as its defaults: amplitude 0, phase 0, multiple k + 1). NaN when the
// path does not exist.
double design_value(const Design& design, const std::string& path);

// True for paths of integer settings (simulation.steps_per_cycle, cycles, cycles_averaged,
// elements) and of harmonic multiples (whole numbers, so that every cycle repeats).
bool is_integer_field(const std::string& path);

struct DesignVariable {
  std::string path;
  double lower = 0.0, upper = 1.0;
  bool integer = false;
};

struct Objective {
  std::string output;     // a SummaryOutput name, e.g. "mean.thrust_N"
  bool maximize = false;
};

// output >= bound (is_lower_bound) or output <= bound.
struct Constraint {
  std::string output;
  double bound = 0.0;
  bool is_lower_bound = true;
};

class FlappingProblem : public opt::Problem {
 public:
  // Throws std::invalid_argument naming the bad variable path or output name.
  FlappingProblem(Design base, std::vector<DesignVariable> variables,
                  std::vector<Objective> objectives, std::vector<Constraint> constraints,
                  double max_out_of_polar_fraction);

  std::size_t dimension() const override { return variables_.size(); }
  std::vector<double> lower_bounds() const override;
  std::vector<double> upper_bounds() const override;
  std::size_t objectives() const override { return objectives_.size(); }
  std::size_t constraints() const override { return constraints_.size(); }
  std::vector<bool> integer_variables() const override;
  std::string name() const override { return "flapping-wing design"; }

  // Simulates the design at x. Objectives are minimised: maximised outputs are negated.
  // Constraints g = (bound - output) / scale for lower bounds, (output - bound) / scale for
  // upper bounds, scale = |bound| (1 when the bound is 0). A simulation with non-finite loads,
  // lifting-line failures or more than the allowed fraction of polar lookups out of range is
  // a failed evaluation with that reason.
  opt::Evaluation evaluate(const std::vector<double>& x) const override;
  // The evaluation of a design already simulated to `summary` (the rules of evaluate()).
  opt::Evaluation evaluation_of(const Summary& summary) const;

  // The base design with x applied.
  Design design_at(const std::vector<double>& x) const;
  // User-facing value of objective k (un-negated) from a minimised value.
  double objective_value(std::size_t k, double minimised) const {
    return objectives_[k].maximize ? -minimised : minimised;
  }
  // Output value of constraint k from g.
  double constraint_output(std::size_t k, double g) const;
  // The same from an evaluation, in the outputs' units; NaN for a failed evaluation.
  double objective_value(std::size_t k, const opt::Evaluation& e) const {
    return e.ok ? objective_value(k, e.objectives[k]) : std::numeric_limits<double>::quiet_NaN();
  }
  double constraint_output(std::size_t k, const opt::Evaluation& e) const {
    return e.ok ? constraint_output(k, e.constraints[k]) : std::numeric_limits<double>::quiet_NaN();
  }
  // The scale of constraint k's g: |bound|, or 1 for a zero bound.
  double constraint_scale(std::size_t k) const;
  const std::vector<DesignVariable>& variables() const { return variables_; }
  const std::vector<Objective>& objective_list() const { return objectives_; }
  const std::vector<Constraint>& constraint_list() const { return constraints_; }
  const Design& base() const { return base_; }

 private:
  Design base_;
  std::vector<DesignVariable> variables_;
  std::vector<Objective> objectives_;
  std::vector<Constraint> constraints_;
  double max_out_of_polar_;
  // Places of the objectives' and constraints' outputs in summary_output_values().
  std::vector<std::size_t> objective_output_, constraint_output_;
};

}  // namespace flapir::study
