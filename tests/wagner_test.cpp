// Wagner's function and the deficiency-function recurrence (model.md §2): the step and ramp
// responses against their closed forms, and a blade element's circulatory lift after a step
// change in angle against 2 pi alpha phi(s).
#include "flapir/physics/wagner.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "flapir/physics/theory.hpp"
#include "flapir/physics/unsteady_section.hpp"
#include "test_support.hpp"

namespace flapir {
namespace {

// Jones's approximation: phi(0) = 1/2 (the exact Wagner value), phi -> 1, increasing.
TEST(Wagner, JonesFunctionLimitsAndMonotonicity) {
  EXPECT_DOUBLE_EQ(wagner_function(0.0), 0.5);
  EXPECT_NEAR(wagner_function(1e4), 1.0, 1e-15);
  for (double s = 0.0; s < 100.0; s += 0.5) EXPECT_LT(wagner_function(s), wagner_function(s + 0.5));
}

// The exact Wagner function (theory::WagnerExact, the Fourier sine transform of Theodorsen's
// F(k)) at model.md's checkpoints, given there to 4 decimals; its limits; and Jones's error
// against it (1.1 % low at s = 1: the accuracy the two-term fit sets).
TEST(Wagner, ExactFunctionMatchesTheCheckpoints) {
  const theory::WagnerExact exact;
  EXPECT_NEAR(exact(0.0), 0.5, 1e-12);
  EXPECT_NEAR(exact(1.0), 0.6006, 5e-5);
  EXPECT_NEAR(exact(5.0), 0.7882, 5e-5);
  EXPECT_NEAR(exact(20.0), 0.9366, 5e-5);
  // Far out it approaches 1 like 1/s (s (1 - phi) = 1.006 at s = 2000), and it rises.
  EXPECT_NEAR(2000.0 * (1.0 - exact(2000.0)), 1.0, 0.01);
  for (double s = 0.0; s < 40.0; s += 0.25) EXPECT_LT(exact(s), exact(s + 0.25)) << s;
  EXPECT_NEAR(wagner_function(1.0) / exact(1.0) - 1.0, -0.0107, 1e-4);
}

// Step input at s = 0 with steps of any size (0.01 to 5, beyond Simpson's 0.5 limit): the
// recurrence is exact for the exponential kernel, so q_eff = phi(s) to 1e-14.
TEST(Wagner, StepResponseIsWagnerFunctionForAnyStep_Exact1e14) {
  for (double ds : {0.01, 0.1, 1.0, 5.0}) {
    WagnerState w;
    w.start(1.0);
    for (int k = 1; k * ds <= 200.0; ++k) {
      const double q_eff = w.advance(1.0, ds);
      ASSERT_NEAR(q_eff, wagner_function(k * ds), 1e-14) << "ds=" << ds << " s=" << k * ds;
    }
  }
}

// Ramp q(s) = s from rest: Duhamel gives q_eff = s - sum A_i (1 - exp(-b_i s)) / b_i; exact
// for piecewise-linear input, so 1e-12 at any step size.
TEST(Wagner, RampResponseMatchesDuhamelClosedForm_Exact1e12) {
  for (double ds : {0.05, 0.5, 2.0}) {
    WagnerState w;
    w.start(0.0);
    for (int k = 1; k * ds <= 100.0; ++k) {
      const double s = k * ds;
      const double expected = s - kWagnerA1 * (1 - std::exp(-kWagnerB1 * s)) / kWagnerB1 -
                              kWagnerA2 * (1 - std::exp(-kWagnerB2 * s)) / kWagnerB2;
      ASSERT_NEAR(w.advance(s, ds), expected, 1e-12 * (1 + s)) << "ds=" << ds << " s=" << s;
    }
  }
}

// Zero reduced-time step (a section at rest in hover): the series branch is continuous with
// the exact form, and the state jumps with the input (phi(0) behaviour).
TEST(Wagner, ZeroStepIsContinuous) {
  for (double z : {0.0, 1e-8, 1e-5, 9.99e-4, 1e-3, 1e-2, 1.0}) {
    const double exact = z == 0.0 ? 1.0 : -std::expm1(-z) / z;
    EXPECT_NEAR(WagnerState::ramp_factor(z, std::exp(-z), z > 0 ? 1.0 / z : 0.0), exact, 2e-13) << "z=" << z;
  }
  WagnerState w;
  w.start(0.0);
  EXPECT_NEAR(w.advance(1.0, 0.0), 0.5, 1e-15);
}

// A blade element started impulsively at 4 deg in a steady stream: its circulatory lift
// coefficient is 2 pi alpha phi(s), s = 2 U t / c, to 1e-12 (thin-airfoil polar).
TEST(Wagner, SectionLiftAfterStepChangeFollowsWagner_Exact1e12) {
  const AirfoilPolar polar = AirfoilPolar::thin_airfoil(30.0);
  SectionParameters p;
  p.chord = 0.2;
  p.polar = &polar;
  UnsteadySection section(p);
  const double u = 15.0, alpha = 4.0 * std::numbers::pi / 180.0, dt = 1e-3;
  const SectionInput in = test::section_input_2d(u, alpha, 0.0, 0.0, 0.0, 0.0);
  section.start(in);
  for (int k = 0; k < 500; ++k) {
    if (k > 0) section.advance(in, dt);
    const double s = 2.0 * u * k * dt / p.chord;
    ASSERT_NEAR(section.loads(0.0).cl, 2.0 * std::numbers::pi * alpha * wagner_function(s), 1e-12)
        << "s=" << s;
  }
}

}  // namespace
}  // namespace flapir
