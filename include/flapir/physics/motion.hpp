// Periodic prescribed motions (model.md §1): angles as Fourier series or tabulated profiles, and
// the whole vehicle's heave and pitch.
#pragma once

#include <string>
#include <vector>

namespace flapir {

// One term of a Fourier series: amplitude * sin(multiple * omega * t + phase).
// `multiple` is the term's frequency as a multiple of the design's flapping frequency
// (the thesis's per-motion angular velocity, Table 4.1, is multiple * 2 pi f).
struct Harmonic {
  double amplitude_deg = 0.0;
  double phase_deg = 0.0;
  double multiple = 1.0;
};

// A sample of a tabulated periodic angle profile: phase in [0, 1) of a cycle, angle in degrees.
struct AngleSample {
  double phase = 0.0;
  double angle_deg = 0.0;
};

// Description of one prescribed angle as a function of time.
// Either a Fourier series (mean + harmonics) or a periodic table (`table` non-empty): a table
// is interpolated by a periodic cubic spline in phase, and `mean_deg` is added to it.
struct AngleMotion {
  double mean_deg = 0.0;
  std::vector<Harmonic> harmonics;
  std::vector<AngleSample> table;
  std::string table_source;  // where the table came from (for messages and reports)
};

// A prescribed coordinate and its first two time derivatives: an angle in rad, rad/s, rad/s^2,
// or a displacement in m, m/s, m/s^2.
struct MotionState {
  double value = 0.0;
  double rate = 0.0;
  double acceleration = 0.0;
};

// A mean plus terms amplitude * sin(omega t + phase) (SI units, omega in rad/s, phase in rad),
// evaluated with analytic derivatives. evaluate() allocates nothing.
class FourierSeries {
 public:
  explicit FourierSeries(double mean = 0.0) : mean_(mean) {}
  // Appends one term.
  void add(double amplitude, double omega, double phase);
  // The sum, its rate and its acceleration at time t (s).
  MotionState evaluate(double t) const;
  // Sum over the terms of |amplitude * omega|: a bound on |rate|.
  double rate_bound() const { return rate_bound_; }

 private:
  struct Term {
    double amplitude = 0.0, omega = 0.0, phase = 0.0;
  };
  double mean_ = 0.0;
  std::vector<Term> terms_;
  double rate_bound_ = 0.0;
};

// Evaluates an AngleMotion with analytic derivatives. Built once; evaluate() allocates nothing.
class PeriodicAngle {
 public:
  // Builds the evaluator for `motion` at flapping frequency `frequency_hz` (> 0).
  // Throws std::invalid_argument for a table with fewer than 3 samples, phases outside [0, 1)
  // or not strictly increasing.
  PeriodicAngle(const AngleMotion& motion, double frequency_hz);
  PeriodicAngle() = default;

  // Angle, rate and acceleration at time t (s).
  MotionState evaluate(double t) const;

  // Largest |rate| bound used by validation: sum over harmonics of |amplitude * omega|, or the
  // largest spline slope of a table (rad/s).
  double rate_bound() const { return rate_bound_; }

 private:
  double frequency_ = 1.0;
  FourierSeries series_;  // the mean and the harmonics
  // Periodic cubic spline of the table: knots in phase, values and second derivatives (rad).
  std::vector<double> knot_phase_, knot_value_, knot_second_;
  double rate_bound_ = 0.0;
};

// One term of the body's heave: amplitude_m * sin(multiple * omega * t + phase).
struct HeaveHarmonic {
  double amplitude_m = 0.0;
  double phase_deg = 0.0;
  double multiple = 1.0;
};

// Prescribed motion of the whole vehicle (model.md §1), entering every element's velocity:
// heave h(t), the body origin's displacement perpendicular to the flight path (up positive, m),
// and body pitch theta_b(t) about the body origin (nose-up positive), which adds to the
// flapping axis's inclination flight.axis_angle_deg. Both are periodic in the flapping cycle.
// Empty (the default): the body flies steadily.
struct BodyMotion {
  std::vector<HeaveHarmonic> heave;
  AngleMotion pitch;  // harmonics or a table; its mean is flight.axis_angle_deg's, so mean_deg = 0
  bool empty() const {
    return heave.empty() && pitch.harmonics.empty() && pitch.table.empty();
  }
};

// The body's state at one instant.
struct BodyState {
  MotionState heave;  // m, m/s, m/s^2, up positive
  MotionState pitch;  // rad, rad/s, rad/s^2, nose-up positive, about the body origin
};

// Evaluates a BodyMotion with analytic derivatives. evaluate() allocates nothing.
class BodyKinematics {
 public:
  // Builds the evaluator at flapping frequency `frequency_hz` (> 0); throws as PeriodicAngle.
  BodyKinematics(const BodyMotion& motion, double frequency_hz);
  BodyKinematics() = default;

  BodyState evaluate(double t) const;

 private:
  FourierSeries heave_;
  PeriodicAngle pitch_;
};

}  // namespace flapir
