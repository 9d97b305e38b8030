// Harmonic pitching and plunging of one blade element against Theodorsen's theory (BAH eqs.
// 5-311, 5-312), in magnitude and phase, for reduced frequencies 0.02 to 1.
//
// Two judges: (1) Theodorsen with the C(k) of the element's own exponential Wagner function
// (Jones's here), which the indicial method reproduces exactly as dt -> 0 — the error must fall
// at second order in the step; (2) Theodorsen with the exact C(k) (Hankel functions): with
// the default, accurate Wagner function within 0.5 % and 0.5 deg; with Jones's, its own error.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <cstdio>
#include <numbers>
#include <vector>

#include "flapir/physics/airfoil_polar.hpp"
#include "flapir/physics/theory.hpp"
#include "test_support.hpp"

namespace flapir {
namespace {

using cd = std::complex<double>;
constexpr double kPi = std::numbers::pi;
// Error of a load with no time-stepping error: the small-amplitude geometry (atan, speed).
constexpr double kAnalyticFloor = 1e-7;

struct Case {
  double k;       // reduced frequency omega b / U
  double a;       // pitch axis, semichords aft of midchord
  bool plunge;    // plunge (k h0 / b = 1e-3) instead of pitch (alpha0 = 1e-3 rad)
};

struct Result {
  cd lift, moment;     // simulated first harmonics
  cd lift_th, moment_th;
};

const AirfoilPolar& thin_polar() {
  static const AirfoilPolar polar = AirfoilPolar::thin_airfoil(30.0);
  return polar;
}

// Simulates the case with n steps per cycle and Wagner function `wagner`, and returns first
// harmonics of lift and moment.
Result simulate(const Case& cs, int n, cd c_of_k, const WagnerFunction& wagner) {
  const double u = 10.0, b = 0.5, rho = 1.2;
  const double omega = cs.k * u / b;
  const double period = 2.0 * kPi / omega;
  const double dt = period / n;
  const double alpha0 = cs.plunge ? 0.0 : 1e-3;
  // Plunge amplitude with induced angle k h0 / b = 1e-3, so that the nonlinear geometry
  // (atan, speed change) stays below 1e-6 of the linear theory.
  const double h0 = cs.plunge ? 1e-3 * b / cs.k : 0.0;
  SectionParameters p;
  p.chord = 2.0 * b;
  p.pitch_axis = 0.5 * (cs.a + 1.0);
  p.moment_axis = p.pitch_axis;
  p.density = rho;
  p.polar = &thin_polar();
  p.wagner = wagner;
  UnsteadySection section(p);
  // Enough cycles for the start transient (slowest decay A exp(-b s)) to fall below 1e-9.
  double settle = 0.0;
  for (int i = 0; i < wagner.terms; ++i) settle = std::max(settle, std::log(wagner.A[i] / 1e-9) / wagner.b[i]);
  const double s_per_cycle = 2.0 * kPi / cs.k;
  const int cycles = static_cast<int>(std::ceil(settle / s_per_cycle)) + 2;
  std::vector<double> lift(n), moment(n);
  for (int step = 0; step < cycles * n; ++step) {
    const double t = step * dt, sn = std::sin(omega * t), cs_ = std::cos(omega * t);
    const double th = alpha0 * sn, thd = alpha0 * omega * cs_, thdd = -alpha0 * omega * omega * sn;
    const double hd = h0 * omega * cs_, hdd = -h0 * omega * omega * sn;
    const SectionInput in = test::section_input_2d(u, th, thd, thdd, hd, hdd);
    if (step == 0) section.start(in); else section.advance(in, dt);
    if (step >= (cycles - 1) * n) {
      const SectionLoads l = section.loads(0.0);
      lift[step - (cycles - 1) * n] = test::vertical_force(l, th);
      moment[step - (cycles - 1) * n] = l.m_pitch_axis;
    }
  }
  // alpha0 sin(wt) = Re(-i alpha0 e^{iwt}).
  const theory::HarmonicLoads th = theory::theodorsen_loads(
      rho, u, b, cs.a, omega, cd(0.0, -h0), cd(0.0, -alpha0), c_of_k);
  return {test::first_harmonic(lift), test::first_harmonic(moment), th.lift, th.moment};
}

double rel(cd x, cd ref) { return std::abs(x - ref) / std::abs(ref); }

std::vector<Case> cases() {
  std::vector<Case> out;
  for (double k : {0.02, 0.05, 0.1, 0.2, 0.5, 1.0})
    for (double a : {-0.5, -0.26, 0.0, 0.5})  // leading quarter, Halfman's 37 % chord, mid, 3/4
      for (bool plunge : {false, true}) out.push_back({k, a, plunge});
  return out;
}

// Against Jones-C(k) Theodorsen: 256 steps per cycle within 1e-4 (lift and moment); halving the
// step divides the error by at least 3.5 (observed order >= 1.8; printed per case).
TEST(Theodorsen, ConvergesAtSecondOrderToJonesTheodorsen_Error256Below1e4) {
  for (const Case& cs : cases()) {
    const cd c = theory::theodorsen_of(kJonesWagner, cs.k);
    double prev_lift = 0.0, prev_moment = 0.0;
    for (int n : {32, 64, 128, 256}) {
      const Result r = simulate(cs, n, c, kJonesWagner);
      const double el = rel(r.lift, r.lift_th);
      // Moment amplitude can vanish for plunge about the quarter chord: scale by lift * b.
      const double em = std::abs(r.moment - r.moment_th) /
                        std::max(std::abs(r.moment_th), 0.5 * std::abs(r.lift_th));
      if (n > 32) {
        const double order_l = std::log2(prev_lift / el), order_m = std::log2(prev_moment / em);
        std::printf("k=%.2f a=%+.2f %s n=%3d lift err %.2e (order %.2f) moment err %.2e (order %.2f)\n",
                    cs.k, cs.a, cs.plunge ? "plunge" : "pitch ", n, el, order_l, em, order_m);
        // About the quarter chord (a = -1/2) the moment has no wake part: it is analytic
        // apparent mass, exact at any step (error at the 1e-9 geometry floor), so no order.
        EXPECT_GT(order_l, 1.8) << "k=" << cs.k << " a=" << cs.a;
        if (prev_moment > kAnalyticFloor) {
          EXPECT_GT(order_m, 1.8) << "k=" << cs.k << " a=" << cs.a;
        } else {
          EXPECT_LT(em, kAnalyticFloor) << "k=" << cs.k << " a=" << cs.a;
        }
      }
      if (n == 256) {
        EXPECT_LT(el, 1e-4) << "k=" << cs.k << " a=" << cs.a << " plunge=" << cs.plunge;
        EXPECT_LT(em, 1e-4) << "k=" << cs.k << " a=" << cs.a << " plunge=" << cs.plunge;
      }
      prev_lift = el;
      prev_moment = em;
    }
  }
}

// Against exact Theodorsen (Hankel functions), 256 steps per cycle: the default, accurate
// Wagner function keeps lift and moment within 0.5 % in magnitude and 0.5 deg in phase for k
// in [0.02, 1], pitch about four axes and plunge (the moment, whose amplitude vanishes for
// plunge about the quarter chord, relative to max(|M|, |L| b / 2)).
TEST(Theodorsen, AccurateWagnerMatchesExactTheodorsen_Within0p5PercentAnd0p5Deg) {
  double worst_mag = 0.0, worst_phase = 0.0, worst_moment = 0.0, worst_moment_phase = 0.0;
  for (const Case& cs : cases()) {
    const Result r = simulate(cs, 256, theory::theodorsen_exact(cs.k), kAccurateWagner);
    const double mag = std::abs(std::abs(r.lift) / std::abs(r.lift_th) - 1.0);
    const double phase = std::abs(std::arg(r.lift / r.lift_th)) * 180.0 / kPi;
    const double scale = std::max(std::abs(r.moment_th), 0.5 * std::abs(r.lift_th));
    const double moment_mag = std::abs(std::abs(r.moment) - std::abs(r.moment_th)) / scale;
    // The moment's phase where its amplitude is not negligible against the scale.
    const double moment_phase = std::abs(r.moment_th) > 0.1 * scale
                                    ? std::abs(std::arg(r.moment / r.moment_th)) * 180.0 / kPi
                                    : 0.0;
    EXPECT_LT(mag, 0.005) << "lift k=" << cs.k << " a=" << cs.a << " plunge=" << cs.plunge;
    EXPECT_LT(phase, 0.5) << "lift k=" << cs.k << " a=" << cs.a << " plunge=" << cs.plunge;
    EXPECT_LT(moment_mag, 0.005) << "moment k=" << cs.k << " a=" << cs.a << " plunge=" << cs.plunge;
    EXPECT_LT(moment_phase, 0.5) << "moment k=" << cs.k << " a=" << cs.a << " plunge=" << cs.plunge;
    worst_mag = std::max(worst_mag, mag);
    worst_phase = std::max(worst_phase, phase);
    worst_moment = std::max(worst_moment, moment_mag);
    worst_moment_phase = std::max(worst_moment_phase, moment_phase);
  }
  std::printf("accurate Wagner against exact Theodorsen: lift %.3f %% %.3f deg, moment %.3f %% %.3f deg\n",
              100.0 * worst_mag, worst_phase, 100.0 * worst_moment, worst_moment_phase);
}

// Jones's Wagner function against exact Theodorsen: its own error, within 2 % in magnitude and
// 1.5 deg in phase for k in [0.02, 1] (wagner: jones reproduces the thesis).
TEST(Theodorsen, JonesWagnerMatchesExactTheodorsenInMagnitudeAndPhase_Within2PercentAnd1p5Deg) {
  for (const Case& cs : cases()) {
    const Result r = simulate(cs, 256, theory::theodorsen_exact(cs.k), kJonesWagner);
    const double mag = std::abs(std::abs(r.lift) / std::abs(r.lift_th) - 1.0);
    const double phase = std::abs(std::arg(r.lift / r.lift_th)) * 180.0 / kPi;
    EXPECT_LT(mag, 0.02) << "lift k=" << cs.k << " a=" << cs.a << " plunge=" << cs.plunge;
    EXPECT_LT(phase, 1.5) << "lift k=" << cs.k << " a=" << cs.a << " plunge=" << cs.plunge;
    const double em = std::abs(r.moment - r.moment_th) /
                      std::max(std::abs(r.moment_th), 0.5 * std::abs(r.lift_th));
    EXPECT_LT(em, 0.03) << "moment k=" << cs.k << " a=" << cs.a << " plunge=" << cs.plunge;
  }
}

// Mean thrust coefficient T / (q c) of a plate plunging with k h0 / b = 1e-3 over one cycle.
double plunge_thrust(double k, int n, const WagnerFunction& wagner) {
  const double u = 10.0, b = 0.5, rho = 1.2;
  const double omega = k * u / b, dt = 2.0 * kPi / omega / n, h0 = 1e-3 * b / k;
  SectionParameters p;
  p.chord = 2.0 * b;
  p.density = rho;
  p.polar = &thin_polar();
  p.wagner = wagner;
  UnsteadySection section(p);
  double settle = 0.0;
  for (int i = 0; i < wagner.terms; ++i) settle = std::max(settle, std::log(wagner.A[i] / 1e-9) / wagner.b[i]);
  const int cycles = static_cast<int>(std::ceil(settle * k / (2.0 * kPi))) + 2;
  double sum = 0.0;
  for (int step = 0; step < cycles * n; ++step) {
    const double t = step * dt;
    const double hd = h0 * omega * std::cos(omega * t), hdd = -h0 * omega * omega * std::sin(omega * t);
    const SectionInput in = test::section_input_2d(u, 0.0, 0.0, 0.0, hd, hdd);
    if (step == 0) section.start(in); else section.advance(in, dt);
    if (step >= (cycles - 1) * n) sum += test::streamwise_force(section.loads(0.0), 0.0);
  }
  return sum / n / (0.5 * rho * u * u * 2.0 * b);
}

// Garrick's mean thrust of a plunging plate (leading-edge suction, C_T = pi k^2 (h0/b)^2 |C|^2):
// with Jones's C(k) within 1e-4 at 256 steps per cycle (measured <= 4.6e-5); against the
// exact C(k) the deviation is the Jones approximation's own |C|^2 error (up to 4.1 % at k = 1,
// 3.4 % at k = 0.2) plus at most 1e-4, k from 0.05 to 1.
TEST(Garrick, PlungingPlateMeanThrust_JonesWithin1e4_ExactWithinJonesError) {
  for (double k : {0.05, 0.1, 0.2, 0.5, 1.0}) {
    const double ct = plunge_thrust(k, 256, kJonesWagner);
    const double h0b = 1e-3 / k;
    const double jones = theory::garrick_plunge_thrust(k, h0b, theory::theodorsen_of(kJonesWagner, k));
    const double exact = theory::garrick_plunge_thrust(k, h0b, theory::theodorsen_exact(k));
    std::printf("k=%.2f C_T %.6e Garrick(Jones) %.6e (%+.2e) Garrick(exact) %.6e (%+.2e)\n", k,
                ct, jones, ct / jones - 1.0, exact, ct / exact - 1.0);
    EXPECT_NEAR(ct / jones, 1.0, 1e-4) << "k=" << k;
    EXPECT_LE(std::abs(ct / exact - 1.0), std::abs(jones / exact - 1.0) + 1e-4) << "k=" << k;
    EXPECT_LT(std::abs(jones / exact - 1.0), 0.045) << "Jones's approximation, k=" << k;
  }
}

// Garrick's mean plunge thrust with the default, accurate Wagner function: within 2 % of the
// exact C(k)'s, k from 0.05 to 1.
TEST(Garrick, AccurateWagnerPlungeThrustWithin2PercentOfExact) {
  for (double k : {0.05, 0.1, 0.2, 0.25, 0.5, 1.0}) {
    const double ct = plunge_thrust(k, 256, kAccurateWagner);
    const double exact = theory::garrick_plunge_thrust(k, 1e-3 / k, theory::theodorsen_exact(k));
    std::printf("k=%.2f C_T %.6e Garrick(exact) %.6e (%+.2e)\n", k, ct, exact, ct / exact - 1.0);
    EXPECT_NEAR(ct / exact, 1.0, 0.02) << "k=" << k;
  }
}

}  // namespace
}  // namespace flapir
