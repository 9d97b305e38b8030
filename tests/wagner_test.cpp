// Wagner's function and the deficiency-function recurrence (model.md §2): the step and ramp
// responses against their closed forms, and a blade element's circulatory lift after a step
// change in angle against 2 pi alpha phi(s).
#include "flapir/physics/wagner.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "flapir/physics/theory.hpp"
#include "flapir/physics/unsteady_section.hpp"
#include "test_support.hpp"

namespace flapir {
namespace {

const WagnerFunction* const kFits[] = {&kJonesWagner, &kAccurateWagner};

// Both fits: phi(0) = 1/2 (the exact Wagner value), phi -> 1, increasing.
TEST(Wagner, FitsLimitsAndMonotonicity) {
  for (const WagnerFunction* w : kFits) {
    EXPECT_DOUBLE_EQ((*w)(0.0), 0.5);
    EXPECT_NEAR((*w)(1e4), 1.0, 1e-14);
    for (double s = 0.0; s < 100.0; s += 0.5) EXPECT_LT((*w)(s), (*w)(s + 0.5));
  }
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
  EXPECT_NEAR(kJonesWagner(1.0) / exact(1.0) - 1.0, -0.0107, 1e-4);
}

// The default fit against the exact function for all s: within 6.6e-4 (its fit's figure) on
// 0..10^4 (even steps to 20, then even in log s), beyond which both are within 1e-4 of 1; and
// the step response within 0.5 % at s = 1, 5, 20 (measured 0.08 %, 0.07 %, 0.02 %; Jones:
// 1.07 %, 0.71 %, 0.42 %).
TEST(Wagner, AccurateFitIsWithin6p6e4OfTheExactFunctionForAllS) {
  const theory::WagnerExact exact;
  double worst = 0.0;
  for (double s = 0.0; s <= 20.0; s += 0.1) worst = std::max(worst, std::abs(kAccurateWagner(s) - exact(s)));
  for (double s = 20.0; s <= 1e4; s *= 1.05) worst = std::max(worst, std::abs(kAccurateWagner(s) - exact(s)));
  EXPECT_LT(worst, 6.6e-4);
  EXPECT_LT(1.0 - kAccurateWagner(1e4), 1e-4);
  for (double s : {1.0, 5.0, 20.0}) {
    EXPECT_LT(std::abs(kAccurateWagner(s) / exact(s) - 1.0), 0.005) << s;
    std::printf("s=%4.0f exact %.5f accurate %+.3f %% Jones %+.3f %%\n", s, exact(s),
                100.0 * (kAccurateWagner(s) / exact(s) - 1.0), 100.0 * (kJonesWagner(s) / exact(s) - 1.0));
  }
}

// Step input at s = 0 with steps of any size (0.01 to 5, beyond Simpson's 0.5 limit): the
// recurrence is exact for the exponential kernel, so q_eff = phi(s) to 1e-14, for both fits.
TEST(Wagner, StepResponseIsWagnerFunctionForAnyStep_Exact1e14) {
  for (const WagnerFunction* f : kFits) {
    for (double ds : {0.01, 0.1, 1.0, 5.0}) {
      WagnerState w;
      w.start(*f, 1.0);
      for (int k = 1; k * ds <= 200.0; ++k) {
        const double q_eff = w.advance(*f, 1.0, ds);
        ASSERT_NEAR(q_eff, (*f)(k * ds), 1e-14) << "terms=" << f->terms << " ds=" << ds << " s=" << k * ds;
      }
    }
  }
}

// Ramp q(s) = s from rest: Duhamel gives q_eff = s - sum A_i (1 - exp(-b_i s)) / b_i; exact
// for piecewise-linear input, so 1e-12 at any step size.
TEST(Wagner, RampResponseMatchesDuhamelClosedForm_Exact1e12) {
  for (const WagnerFunction* f : kFits) {
    for (double ds : {0.05, 0.5, 2.0}) {
      WagnerState w;
      w.start(*f, 0.0);
      for (int k = 1; k * ds <= 100.0; ++k) {
        const double s = k * ds;
        double expected = s;
        for (int i = 0; i < f->terms; ++i) expected -= f->A[i] * (1 - std::exp(-f->b[i] * s)) / f->b[i];
        ASSERT_NEAR(w.advance(*f, s, ds), expected, 1e-12 * (1 + s)) << "terms=" << f->terms << " ds=" << ds << " s=" << s;
      }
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
  for (const WagnerFunction* f : kFits) {
    WagnerState w;
    w.start(*f, 0.0);
    EXPECT_NEAR(w.advance(*f, 1.0, 0.0), 0.5, 1e-15);
  }
}

// A blade element started impulsively at 4 deg in a steady stream: its circulatory lift
// coefficient is 2 pi alpha phi(s), s = 2 U t / c, to 1e-12 (thin-airfoil polar; the default,
// accurate fit).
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
    ASSERT_NEAR(section.loads(0.0).cl, 2.0 * std::numbers::pi * alpha * kAccurateWagner(s), 1e-12)
        << "s=" << s;
  }
}

}  // namespace
}  // namespace flapir
