// Periodic prescribed motions (model.md §1): Fourier series with analytic derivatives, and
// tabulated profiles through a periodic cubic spline (continuous angle, rate and acceleration);
// the body's heave and pitch from the same series.
#include "flapir/physics/motion.hpp"

#include <Eigen/Dense>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace flapir {

namespace {
constexpr double kDeg = std::numbers::pi / 180.0;
}

void FourierSeries::add(double amplitude, double omega, double phase) {
  terms_.push_back({amplitude, omega, phase});
  rate_bound_ += std::abs(amplitude * omega);
}

MotionState FourierSeries::evaluate(double t) const {
  MotionState s{mean_, 0.0, 0.0};
  for (const Term& term : terms_) {
    const double arg = term.omega * t + term.phase;
    const double sn = std::sin(arg), cs = std::cos(arg);
    s.value += term.amplitude * sn;
    s.rate += term.amplitude * term.omega * cs;
    s.acceleration -= term.amplitude * term.omega * term.omega * sn;
  }
  return s;
}

PeriodicAngle::PeriodicAngle(const AngleMotion& motion, double frequency_hz)
    : frequency_(frequency_hz), series_(motion.mean_deg * kDeg) {
  if (!(frequency_hz > 0.0)) throw std::invalid_argument("frequency must be > 0");
  const double omega = 2.0 * std::numbers::pi * frequency_hz;
  for (const Harmonic& h : motion.harmonics) {
    if (h.amplitude_deg == 0.0) continue;
    series_.add(h.amplitude_deg * kDeg, h.multiple * omega, h.phase_deg * kDeg);
  }
  rate_bound_ = series_.rate_bound();
  if (motion.table.empty()) return;

  const std::size_t n = motion.table.size();
  if (n < 3) throw std::invalid_argument("a motion table needs at least 3 samples");
  for (std::size_t i = 0; i < n; ++i) {
    const double p = motion.table[i].phase;
    if (!(p >= 0.0 && p < 1.0)) throw std::invalid_argument("table phase must lie in [0, 1)");
    if (i > 0 && !(p > motion.table[i - 1].phase))
      throw std::invalid_argument("table phases must be strictly increasing");
    knot_phase_.push_back(p);
    knot_value_.push_back(motion.table[i].angle_deg * kDeg);
  }
  // Periodic cubic spline: solve for second derivatives M_i (cyclic tridiagonal system).
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(n));
  Eigen::VectorXd rhs(static_cast<Eigen::Index>(n));
  auto h = [&](std::size_t i) {  // interval from knot i to knot i+1 (wrapping)
    const double next = (i + 1 < n) ? knot_phase_[i + 1] : knot_phase_[0] + 1.0;
    return next - knot_phase_[i];
  };
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t im = (i + n - 1) % n, ip = (i + 1) % n;
    const double hm = h(im), hp = h(i);
    const auto ei = static_cast<Eigen::Index>(i);
    a(ei, static_cast<Eigen::Index>(im)) += hm / 6.0;
    a(ei, ei) += (hm + hp) / 3.0;
    a(ei, static_cast<Eigen::Index>(ip)) += hp / 6.0;
    rhs(ei) = (knot_value_[ip] - knot_value_[i]) / hp - (knot_value_[i] - knot_value_[im]) / hm;
  }
  const Eigen::VectorXd m = a.partialPivLu().solve(rhs);
  knot_second_.assign(m.data(), m.data() + n);
  // Rate bound from the largest secant slope plus curvature allowance.
  double slope = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t ip = (i + 1) % n;
    slope = std::max(slope, std::abs(knot_value_[ip] - knot_value_[i]) / h(i) +
                                std::abs(knot_second_[i]) * h(i) + std::abs(knot_second_[ip]) * h(i));
  }
  rate_bound_ += slope * frequency_hz;
}

MotionState PeriodicAngle::evaluate(double t) const {
  MotionState s = series_.evaluate(t);
  if (knot_phase_.empty()) return s;

  // Spline in phase p = f t (mod 1); d/dt = f d/dp.
  double p = frequency_ * t;
  p -= std::floor(p);
  const std::size_t n = knot_phase_.size();
  // Knot i with knot_phase_[i] <= p (wrapping below the first knot to the last interval).
  std::size_t i = n - 1;
  if (p >= knot_phase_[0]) {
    std::size_t lo = 0, hi = n;  // binary search: allocation-free
    while (hi - lo > 1) {
      const std::size_t mid = (lo + hi) / 2;
      (knot_phase_[mid] <= p ? lo : hi) = mid;
    }
    i = lo;
  }
  const std::size_t ip = (i + 1) % n;
  const double p0 = knot_phase_[i];
  const double p1 = (ip == 0) ? knot_phase_[0] + 1.0 : knot_phase_[ip];
  double x = p - p0;
  if (x < 0.0) x += 1.0;
  const double hh = p1 - p0, u = p1 - p0 - x;
  const double y0 = knot_value_[i], y1 = knot_value_[ip];
  const double m0 = knot_second_[i], m1 = knot_second_[ip];
  const double value = m0 * u * u * u / (6 * hh) + m1 * x * x * x / (6 * hh) +
                       (y0 / hh - m0 * hh / 6) * u + (y1 / hh - m1 * hh / 6) * x;
  const double dvalue = -m0 * u * u / (2 * hh) + m1 * x * x / (2 * hh) - (y0 / hh - m0 * hh / 6) +
                        (y1 / hh - m1 * hh / 6);
  const double d2value = m0 * u / hh + m1 * x / hh;
  s.value += value;
  s.rate += dvalue * frequency_;
  s.acceleration += d2value * frequency_ * frequency_;
  return s;
}

BodyKinematics::BodyKinematics(const BodyMotion& motion, double frequency_hz)
    : pitch_(motion.pitch, frequency_hz) {
  const double omega = 2.0 * std::numbers::pi * frequency_hz;
  for (const HeaveHarmonic& h : motion.heave) {
    if (h.amplitude_m == 0.0) continue;
    heave_.add(h.amplitude_m, h.multiple * omega, h.phase_deg * kDeg);
  }
}

BodyState BodyKinematics::evaluate(double t) const {
  return {heave_.evaluate(t), pitch_.evaluate(t)};
}

}  // namespace flapir
