// Prescribed angles: Fourier series and periodic tables, with analytic derivatives.
#include "flapir/physics/motion.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace flapir {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// Central differences of value and rate reproduce rate and acceleration (h = 1e-6 s: 1e-6).
void expect_consistent_derivatives(const PeriodicAngle& a, double t) {
  const double h = 1e-6;
  const MotionState s = a.evaluate(t), p = a.evaluate(t + h), m = a.evaluate(t - h);
  EXPECT_NEAR(s.rate, (p.value - m.value) / (2 * h), 1e-6 * (1 + std::abs(s.rate))) << "t=" << t;
  EXPECT_NEAR(s.acceleration, (p.rate - m.rate) / (2 * h), 1e-5 * (1 + std::abs(s.acceleration)))
      << "t=" << t;
}

TEST(Motion, FourierSeriesValueAndDerivatives) {
  AngleMotion m;
  m.mean_deg = 5.0;
  m.harmonics = {{30.0, 20.0, 1.0}, {5.0, -45.0, 3.0}};
  const double f = 2.5, w = 2 * std::numbers::pi * f;
  const PeriodicAngle a(m, f);
  for (double t : {0.0, 0.013, 0.1, 0.37}) {
    const double expected = (5.0 + 30.0 * std::sin(w * t + 20 * kDeg) +
                             5.0 * std::sin(3 * w * t - 45 * kDeg)) * kDeg;
    EXPECT_NEAR(a.evaluate(t).value, expected, 1e-14);
    expect_consistent_derivatives(a, t);
  }
}

// A table sampled from a sinusoid (48 samples) reproduces it within 1e-5 rad in value
// (periodic cubic spline error ~ h^4), 1e-3 relative in rate, across the wrap-around.
TEST(Motion, PeriodicTableReproducesSinusoidAcrossTheWrap) {
  AngleMotion m;
  for (int i = 0; i < 48; ++i) {
    const double p = i / 48.0;
    m.table.push_back({p, 20.0 * std::sin(2 * std::numbers::pi * p)});
  }
  const double f = 4.0, w = 2 * std::numbers::pi * f;
  const PeriodicAngle a(m, f);
  for (double t : {0.0, 0.01, 0.1249, 0.2499, 0.26, 1.0 / f - 1e-4}) {
    const MotionState s = a.evaluate(t);
    EXPECT_NEAR(s.value, 20.0 * kDeg * std::sin(w * t), 1e-5) << "t=" << t;
    EXPECT_NEAR(s.rate, 20.0 * kDeg * w * std::cos(w * t), 1e-3 * 20.0 * kDeg * w) << "t=" << t;
    expect_consistent_derivatives(a, t);
  }
  // Periodic: one cycle later, the same state.
  EXPECT_NEAR(a.evaluate(0.03).value, a.evaluate(0.03 + 1.0 / f).value, 1e-13);
}

TEST(Motion, RejectsBadTables) {
  AngleMotion m;
  m.table = {{0.0, 1.0}, {0.5, 2.0}};
  EXPECT_THROW(PeriodicAngle(m, 1.0), std::invalid_argument);
  m.table = {{0.0, 1.0}, {0.5, 2.0}, {0.4, 0.0}};
  EXPECT_THROW(PeriodicAngle(m, 1.0), std::invalid_argument);
  m.table = {{0.0, 1.0}, {0.5, 2.0}, {1.0, 0.0}};
  EXPECT_THROW(PeriodicAngle(m, 1.0), std::invalid_argument);
  EXPECT_THROW(PeriodicAngle(AngleMotion{}, 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace flapir
