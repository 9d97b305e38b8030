// Periodic prescribed angles: Fourier series or tabulated profiles (model.md §1).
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

// Angle and its first two time derivatives, in radians, rad/s, rad/s^2.
struct AngleState {
  double value = 0.0;
  double rate = 0.0;
  double acceleration = 0.0;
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
  AngleState evaluate(double t) const;

  // Largest |rate| bound used by validation: sum over harmonics of |amplitude * omega|, or the
  // largest spline slope of a table (rad/s).
  double rate_bound() const { return rate_bound_; }

 private:
  struct Term {
    double amplitude = 0.0;  // rad
    double omega = 0.0;      // rad/s
    double phase = 0.0;      // rad
  };
  double mean_ = 0.0;
  double frequency_ = 1.0;
  std::vector<Term> terms_;
  // Periodic cubic spline of the table: knots in phase, values and second derivatives (rad).
  std::vector<double> knot_phase_, knot_value_, knot_second_;
  double rate_bound_ = 0.0;
};

}  // namespace flapir
