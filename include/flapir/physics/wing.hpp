// One wing of a FlappingMAV: kinematics, blade elements and finite-span correction (model.md
// §1-§4, thesis ch. 3-4). The simulated wing is the right one; loads of its mirror image are
// added by FlappingMAV.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "flapir/physics/design.hpp"
#include "flapir/physics/lifting_line.hpp"
#include "flapir/physics/motion.hpp"
#include "flapir/physics/unsteady_section.hpp"

namespace flapir {

// Loads and angles of one (right) wing at one step, in body axes about the body origin.
struct WingStep {
  Eigen::Vector3d force = Eigen::Vector3d::Zero();   // N
  Eigen::Vector3d moment = Eigen::Vector3d::Zero();  // N m, about the body origin
  double power = 0.0;          // aerodynamic power required, W (model.md §4)
  double axis_moment = 0.0;    // torsional moment about the moment-reference axis, N m
  double flap_deg = 0.0, sweep_deg = 0.0, pitch_root_deg = 0.0, pitch_tip_deg = 0.0;
  double flap_rate = 0.0;      // d beta / dt, rad/s (downstroke: < 0)
  Eigen::Vector3d tip = Eigen::Vector3d::Zero();  // wing-tip position in body axes, m
  int out_of_range = 0;        // elements whose effective angle left the polar
  // With a Reynolds-number set: elements outside its Reynolds range, and the least and greatest
  // element Reynolds numbers (0 without a set).
  int reynolds_outside = 0;
  double reynolds_min = 0.0, reynolds_max = 0.0;
  // Effective angle of attack (the angle entering the polar, deg): its least and greatest over
  // the elements, and at the elements nearest 25, 50 and 75 % of the span (kAngleStations).
  double alpha_eff_min_deg = 0.0, alpha_eff_max_deg = 0.0;
  double alpha_eff_station_deg[3] = {0.0, 0.0, 0.0};
  int lifting_line_iterations = 0;
  bool lifting_line_converged = true;
};

// Span fractions r / R of the stations at which WingStep reports the effective angle.
inline constexpr double kAngleStations[3] = {0.25, 0.5, 0.75};

class Wing {
 public:
  // Builds the wing's elements for `design` (already validated) and settings.
  Wing(const WingDesign& design, const FlightCondition& flight, double frequency_hz,
       const SimulationSettings& settings);

  // Resets the state and starts impulsively at t = 0 with the body in state `body` (returns the
  // step-0 loads).
  WingStep start(bool finite_span, const BodyState& body);
  // Advances the state from the last step by dt to time t, where the body is in state `body`,
  // and returns the loads; the lifting line runs only when `finite_span` is true (the shed-wake
  // state does not depend on it, so skipping it in unlogged cycles changes nothing else; thesis
  // §4.2 step 10; dynamic stall's states follow the 2-D angles in those cycles).
  WingStep advance(double t, double dt, bool finite_span, const BodyState& body);

  double area() const { return area_; }                  // one wing, m^2
  double mean_chord() const { return mean_chord_; }      // mean aerodynamic chord, m
  double span() const { return span_; }                  // root-to-tip length R, m
  int elements() const { return static_cast<int>(r_.size()); }
  // Mean wing-tip speed over one cycle, relative to the body (m/s).
  double mean_tip_speed(double frequency_hz, int samples) const;
  // Element radii (m from the root) and strip widths (m), and element i's sectional force per
  // unit span in body axes at the last step (N/m), for spanwise distributions.
  const std::vector<double>& radii() const { return r_; }
  const std::vector<double>& widths() const { return dr_; }
  Eigen::Vector3d force_per_span(std::size_t i) const;
  const LiftingLine& lifting_line() const { return lifting_line_; }

 private:
  // Projections of the air velocity at the root and the span axis's motion on the unpitched
  // section frame at one step (see wing.cpp), and the frame's rotation rate about e_s and its
  // derivative.
  struct FrameProjections {
    double air_c = 0.0, rate_c = 0.0, air_n = 0.0, rate_n = 0.0;
    double air_xc = 0.0, rate_xc = 0.0, air_xn = 0.0, rate_xn = 0.0;
    double air_acc_c = 0.0, air_acc_n = 0.0, acc_c = 0.0, acc_n = 0.0;
    double frame_rate = 0.0, frame_acc = 0.0;
  };
  WingStep evaluate(double t, double dt, bool first, bool finite_span, const BodyState& body);
  // |de_s/dt| (rad/s) at `samples` instants evenly over one cycle (mean tip speed, the
  // unsteady wake's convection speeds).
  std::vector<double> span_axis_rates(double frequency_hz, int samples) const;
  // Each element's pitch (sin_theta_, cos_theta_) and kinematic inputs for this step.
  void set_section_inputs(const FrameProjections& f, const MotionState& pitch,
                          const MotionState& twist);

  WingDesign design_;
  double flight_speed_ = 0.0, axis_angle_ = 0.0;  // V_inf (m/s), gamma (rad)
  Eigen::Vector3d root_;
  PeriodicAngle flap_, sweep_, pitch_, twist_;
  double span_ = 0.0, area_ = 0.0, mean_chord_ = 0.0;
  FiniteSpanMode mode_;
  double tolerance_;
  int max_iterations_;
  // Parameters per element.
  std::vector<double> r_, r_over_span_, dr_;
  std::size_t station_element_[3] = {0, 0, 0};  // the elements nearest kAngleStations
  SectionArray sections_;
  LiftingLine lifting_line_;
  // Work arrays (sized once).
  // (alpha_i_ and speed_ratio_: the lifting line's outputs; alpha_i_ 0 where it does not run,
  // speed_ratio_ 1 from construction, moved only by the unsteady wake's line, which runs at
  // every step.)
  std::vector<double> alpha_i_, speed_ratio_, theta_, cos_theta_, sin_theta_;
  // The last step's unpitched section frame (force_per_span).
  Eigen::Vector3d e_c0_ = Eigen::Vector3d::UnitX(), e_n0_ = -Eigen::Vector3d::UnitZ();
};

}  // namespace flapir
