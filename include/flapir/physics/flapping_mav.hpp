// FlappingMAV: one complete flapping-wing design and its simulation (thesis ch. 4).
//
// Totals (model.md §4): each wing's loads plus its mirror image's (y -> -y: force (Fx, -Fy, Fz),
// moment (-Mx, My, -Mz)); lift L = Fx sin(phi) - Fz cos(phi), thrust T = Fx cos(phi) +
// Fz sin(phi) (thesis eqs. 3.43-3.44) with phi = gamma + theta_b(t) the body axes' inclination to
// the flight path (gamma = flight.axis_angle_deg; theta_b the body pitch of design.body). Forces
// and moments are in the body axes of the instant; power includes the work of the body's heave
// and pitch (Wing). Coefficients C = F / (q_ref S) with S the area of all
// wings (both sides), q_ref = 1/2 rho V_ref^2, V_ref = V_inf, or in hover the configured
// reference speed or the first wing's mean tip speed; moments also divided by the mean
// aerodynamic chord; power coefficient P / (q_ref S V_ref).
#pragma once

#include <string>
#include <vector>

#include "flapir/physics/design.hpp"
#include "flapir/physics/wing.hpp"

namespace flapir {

// Dimensional loads of the whole vehicle (or one wing pair) at one instant or averaged.
struct Loads {
  double fx = 0, fy = 0, fz = 0;  // N, body axes
  double mx = 0, my = 0, mz = 0;  // N m, about the body origin
  double lift = 0, thrust = 0;    // N
  double power = 0;               // W, aerodynamic power required
  Loads& operator+=(const Loads& o);
  Loads& operator*=(double s);
};

// Non-dimensional coefficients of a Loads value.
struct Coefficients {
  double cl = 0, ct = 0, cfx = 0, cfy = 0, cfz = 0, cmx = 0, cmy = 0, cmz = 0, cp = 0;
};

// Averages and extremes over the averaged cycles.
struct Summary {
  // Downstroke: d beta / dt < 0 of the first wing, upstroke > 0; NaN when the wing does not flap.
  Loads mean, downstroke, upstroke;
  Coefficients mean_coefficients, downstroke_coefficients, upstroke_coefficients;
  // Extremes of the vehicle's loads over the averaged cycles, between the steps too: of the
  // periodic cubic interpolant through the steps' values (cycle_extremes.hpp), so they may
  // exceed every step's value in the history.
  double peak_lift = 0, min_lift = 0, peak_thrust = 0, min_thrust = 0;  // N
  double peak_power = 0, min_power = 0;                                 // W
  // Propulsive efficiency T V_inf / P (model.md §4); NaN unless T > 0, P > 0 and V_inf > 0.
  double efficiency = 0;
  double reference_speed = 0;  // m/s
  double reference_area = 0;   // m^2, all wings, both sides
  double mean_chord = 0;       // m
  int steps = 0;               // steps simulated
  int averaged_steps = 0;
  double out_of_range_fraction = 0;  // element-steps outside a polar (averaged cycles)
  double mean_lifting_line_iterations = 0;
  int lifting_line_failures = 0;     // steps whose lifting line did not converge
  bool finite = true;                // every averaged load is finite
  double run_time_s = 0;             // wall time of simulate()
};

// How one wing pair's elements used their polar over the averaged cycles of the last
// simulate(): the fraction of element-steps whose effective angle fell outside the polar's
// angle range (where the table is held at its end rows), the effective angles reached and the
// polar's range; with a Reynolds-number set, the range any of its polars covers (each element
// is out of the polar outside the range of the two polars it interpolates), and the fraction
// of element-steps outside its Reynolds range (held at its first or last polar), the element
// Reynolds numbers reached and the set's range (0 without a set).
struct PolarUse {
  std::string wing, polar;  // the wing's and the polar's (or set's) names
  double out_of_range_fraction = 0.0;
  double alpha_min_deg = 0.0, alpha_max_deg = 0.0;  // effective angles reached
  double polar_min_deg = 0.0, polar_max_deg = 0.0;  // the polar's angle range
  bool reynolds_set = false;
  double reynolds_outside_fraction = 0.0;
  double reynolds_min = 0.0, reynolds_max = 0.0;            // reached
  double set_reynolds_min = 0.0, set_reynolds_max = 0.0;    // the set's range
};

// One named averaged result, e.g. {"mean.lift_N", 2.25}. Names: "<set>.<quantity>" with set
// mean | downstroke | upstroke and quantity lift_N, thrust_N, power_W, Fx_N, Fy_N, Fz_N, Mx_Nm,
// My_Nm, Mz_Nm, CL, CT, CP, CFx, CFz, CMy; "extremes.<q>" with q lift_max_N, lift_min_N,
// thrust_max_N, thrust_min_N, power_max_W, power_min_W; and "propulsive_efficiency".
struct SummaryOutput {
  std::string name;
  double value;
};

// All named results of `summary`, in the order above (the summary file's order).
std::vector<SummaryOutput> summary_outputs(const Summary& summary);

// Their names, in the same order (the index of a name is its place in summary_outputs()).
// Built once.
const std::vector<std::string>& summary_output_names();

// Their values alone, in the same order (for callers that resolved names to places once).
std::vector<double> summary_output_values(const Summary& summary);

// Time history of the averaged cycles: one row per step, columns named with units: time (s),
// phase in the cycle, the body's heave (m, up) and pitch (deg, nose-up); then per wing
// pair "<name>.<column>": flap angle (deg) and rate (deg/s; downstroke < 0), sweep, root and
// tip pitch angles (deg), the right wing's tip
// position (m, body axes), and the pair's Fx, Fz (N), My (N m), lift, thrust (N), power (W) and
// torsional moment about the moment axis (N m), and the right wing's effective angle of attack
// (deg): least and greatest over its elements and at the elements nearest 25, 50 and 75 % of
// its span; then the vehicle's totals and coefficients.
// (Thesis Table 4.1 argument 0: loads and geometry logging.)
// Also the spanwise lift distribution of the first wing pair's right wing at every step.
struct History {
  std::vector<std::string> columns;
  std::vector<double> values;  // row-major, columns.size() per row
  std::size_t rows() const { return columns.empty() ? 0 : values.size() / columns.size(); }
  // The values of the column named `name`, one per row; std::out_of_range when there is none.
  std::vector<double> column(const std::string& name) const;
  std::vector<double> radii_m;        // the first wing's element radii from its root, m
  std::vector<double> widths_m;       // and its strip widths, m
  std::vector<double> lift_per_span;  // row-major, radii_m.size() per row: lift per unit span, N/m
};

// The size of simulate(&history)'s history of `design`, from the settings alone (before
// anything is allocated).
struct HistorySize {
  long long rows = 0;         // steps_per_cycle * cycles_averaged
  std::size_t columns = 0;    // History::columns
  std::size_t spanwise = 0;   // values per row of History::lift_per_span
  double memory_bytes = 0.0;  // the history and the lifting-line matrices
};
HistorySize history_size(const Design& design);

class FlappingMAV {
 public:
  // Builds the design. Throws std::invalid_argument with validate()'s message when invalid.
  explicit FlappingMAV(Design design);

  // Runs cycles * steps_per_cycle steps from an impulsive start and returns the averages of the
  // last cycles_averaged cycles. When `history` is given, it receives the time history of those
  // cycles (allocated before the time loop; the loop itself allocates nothing).
  Summary simulate(History* history = nullptr);

  const Design& design() const { return design_; }
  const std::vector<Wing>& wings() const { return wings_; }
  // Coefficients of `loads` with this design's reference values.
  Coefficients coefficients(const Loads& loads) const;
  // Per wing, in design order: how the last simulate()'s averaged cycles used the polar.
  const std::vector<PolarUse>& polar_use() const { return polar_use_; }
  double reference_speed() const { return reference_speed_; }
  double reference_area() const { return reference_area_; }

 private:
  Design design_;
  BodyKinematics body_;
  std::vector<Wing> wings_;
  std::vector<PolarUse> polar_use_;  // sized and named by the constructor
  // The vehicle's lift, thrust and power at each step of the averaged cycles (sized by the
  // constructor), from which simulate() takes the extremes.
  std::vector<double> averaged_lift_, averaged_thrust_, averaged_power_;
  double reference_speed_ = 0, reference_area_ = 0, mean_chord_ = 0;
};

}  // namespace flapir
