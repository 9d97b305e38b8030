// Body motion (heave and body pitch of the whole vehicle) through the vehicle pipeline: a 2-D
// strip heaving and pitching about the body origin against Theodorsen's theory with the exact
// C(k) (BAH eqs. 5-311, 5-312) and Garrick's plunge thrust; and the power's bookkeeping with
// flap, sweep, heave and body pitch together.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <complex>
#include <cstdio>
#include <numbers>

#include "flapir/physics/flapping_mav.hpp"
#include "flapir/physics/theory.hpp"
#include "test_support.hpp"

namespace flapir {
namespace {

using cd = std::complex<double>;
constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;

// A strip of chord 2b = 1 m and span 1 m (one element, no finite-span correction: 2-D) in a
// stream of 10 m/s, its quarter chord on the wing line, the body origin `axis` of the chord aft
// of the leading edge; heaving with induced angle k h0 / b = 1e-3 or pitching by 1e-3 rad, at
// reduced frequency k; 256 steps per cycle, and enough cycles for the impulsive start to decay
// below 1e-9.
struct Strip {
  static constexpr double u = 10.0, b = 0.5, rho = 1.2, span = 1.0;
  double k, axis;
  bool heave;
  double omega() const { return k * u / b; }
  double h0() const { return heave ? 1e-3 * b / k : 0.0; }
  double alpha0() const { return heave ? 0.0 : 1e-3; }

  Design design() const {
    Design d = test::rectangular_design(u, span, 2.0 * b);
    d.flight.density = rho;
    d.frequency_hz = omega() / (2.0 * kPi);
    WingDesign& w = d.wings[0];
    w.geometry.pitch_axis = 0.25;
    w.geometry.root_x = (axis - 0.25) * 2.0 * b;
    if (heave) {
      d.body.heave = {{h0(), 0.0, 1.0}};
    } else {
      d.body.pitch.harmonics = {{alpha0() / kDeg, 0.0, 1.0}};
    }
    SimulationSettings& s = d.simulation;
    s.elements = 1;
    s.finite_span = FiniteSpanMode::kNone;
    s.steps_per_cycle = 256;
    double settle = 0.0;
    for (int i = 0; i < kAccurateWagner.terms; ++i)
      settle = std::max(settle, std::log(kAccurateWagner.A[i] / 1e-9) / kAccurateWagner.b[i]);
    s.cycles = static_cast<int>(std::ceil(settle * k / (2.0 * kPi))) + 2;
    return d;
  }

  // Theodorsen's lift and moment about the body origin per unit span for this motion: heave
  // h0 sin(wt) up is BAH's plunge -h0 sin(wt) = Re(i h0 e^{iwt}) (positive down); pitch
  // alpha0 sin(wt) = Re(-i alpha0 e^{iwt}).
  theory::HarmonicLoads theory() const {
    return theory::theodorsen_loads(rho, u, b, 2.0 * axis - 1.0, omega(), cd(0.0, h0()),
                                    cd(0.0, -alpha0()), theory::theodorsen_exact(k));
  }
};

// Heave and body pitch of a strip about the body origin at the leading edge, the quarter chord,
// Halfman's 37 % chord, mid-chord and the three-quarter chord, k from 0.02 to 1: lift and
// moment about the origin within 0.5 % in magnitude and 0.5 deg in phase of exact Theodorsen
// (the moment relative to max(|M|, |L| b / 2), its phase where |M| is above a tenth of that).
TEST(BodyMotion, HeaveAndBodyPitchOfAStripMatchExactTheodorsen_Within0p5PercentAnd0p5Deg) {
  double worst[4] = {0.0, 0.0, 0.0, 0.0};
  for (const bool heave : {true, false}) {
    for (const double axis : {0.0, 0.25, 0.37, 0.5, 0.75}) {
      for (const double k : {0.02, 0.05, 0.1, 0.2, 0.5, 1.0}) {
        const Strip strip{k, axis, heave};
        History h;
        FlappingMAV(strip.design()).simulate(&h);
        // Per unit span: the pair's loads over both wings' spans.
        std::vector<double> lift = h.column("lift_N"), moment = h.column("My_Nm");
        for (double& l : lift) l /= 2.0 * Strip::span;
        for (double& m : moment) m /= 2.0 * Strip::span;
        const cd l = test::first_harmonic(lift), m = test::first_harmonic(moment);
        const theory::HarmonicLoads th = strip.theory();
        const double mag = std::abs(std::abs(l) / std::abs(th.lift) - 1.0);
        const double phase = std::abs(std::arg(l / th.lift)) / kDeg;
        const double scale = std::max(std::abs(th.moment), Strip::b * std::abs(th.lift) / 2.0);
        const double moment_mag = std::abs(std::abs(m) - std::abs(th.moment)) / scale;
        const double moment_phase =
            std::abs(th.moment) > 0.1 * scale ? std::abs(std::arg(m / th.moment)) / kDeg : 0.0;
        const std::string where = std::string(heave ? "heave" : "pitch") +
                                  " axis=" + std::to_string(axis) + " k=" + std::to_string(k);
        EXPECT_LT(mag, 0.005) << where;
        EXPECT_LT(phase, 0.5) << where;
        EXPECT_LT(moment_mag, 0.005) << where;
        EXPECT_LT(moment_phase, 0.5) << where;
        const double errors[4] = {mag, phase, moment_mag, moment_phase};
        for (int i = 0; i < 4; ++i) worst[i] = std::max(worst[i], errors[i]);
      }
    }
  }
  std::printf("body heave and pitch against exact Theodorsen: lift %.3f %% %.3f deg, "
              "moment %.3f %% %.3f deg\n",
              100.0 * worst[0], worst[1], 100.0 * worst[2], worst[3]);
}

// Garrick's mean thrust of the heaving strip (C_T = pi k^2 (h0/b)^2 |C|^2 per unit span, exact
// C(k)): within 2 %, k from 0.05 to 1.
TEST(BodyMotion, HeavingStripMeanThrustMatchesGarrick_Within2Percent) {
  for (const double k : {0.05, 0.1, 0.2, 0.25, 0.5, 1.0}) {
    const Strip strip{k, 0.25, true};
    const Summary s = FlappingMAV(strip.design()).simulate();
    const double ct = s.mean.thrust / (2.0 * Strip::span) /
                      (0.5 * Strip::rho * Strip::u * Strip::u * 2.0 * Strip::b);
    const double garrick =
        theory::garrick_plunge_thrust(k, strip.h0() / Strip::b, theory::theodorsen_exact(k));
    std::printf("k=%.2f C_T %.6e Garrick %.6e (%+.2e)\n", k, ct, garrick, ct / garrick - 1.0);
    EXPECT_NEAR(ct / garrick, 1.0, 0.02) << "k=" << k;
  }
}

// With no pitch rate of the wing, the element sum P = -sum(f . v + m omega . e_s) must equal
// -F . (v_o - omega_w x root) - Omega . M_o at every step (1e-10 relative), for flap and sweep
// (omega_w = -Lambdadot z - betadot e_c0 about the root) on a body heaving at v_o and pitching at
// omega_b = (0, q, 0) about the origin, Omega = omega_w + omega_b, M_o the moment about the origin.
TEST(BodyMotion, PowerIncludesTheWorkOfHeaveAndBodyPitch) {
  Design d = test::offset_flap_sweep_design();
  d.flight.axis_angle_deg = 7.0;
  d.body.heave = {{0.02, 30.0, 1.0}, {0.005, 0.0, 2.0}};
  d.body.pitch.harmonics = {{6.0, -40.0, 1.0}};
  const WingDesign& w = d.wings[0];
  Wing wing(w, d.flight, d.frequency_hz, d.simulation);
  const BodyKinematics body(d.body, d.frequency_hz);
  const PeriodicAngle flap(w.kinematics.flap, d.frequency_hz), sweep(w.kinematics.sweep, d.frequency_hz);
  wing.start(true, body.evaluate(0.0));
  const double dt = 1.0 / (d.frequency_hz * 80);
  const Eigen::Vector3d root(0.02, 0.03, -0.01);
  double largest_body_share = 0.0;
  for (int k = 1; k < 160; ++k) {
    const double t = k * dt;
    const BodyState bs = body.evaluate(t);
    const WingStep s = wing.advance(t, dt, true, bs);
    const MotionState b = flap.evaluate(t), l = sweep.evaluate(t);
    const Eigen::Vector3d e_c0(std::cos(l.value), -std::sin(l.value), 0.0);
    const Eigen::Vector3d omega_w = Eigen::Vector3d(0, 0, -l.rate) - b.rate * e_c0;
    const Eigen::Vector3d omega = omega_w + Eigen::Vector3d(0.0, bs.pitch.rate, 0.0);
    const double phi = 7.0 * kDeg + bs.pitch.value;
    // Heave up: -z of the flight-path frame, in body components.
    const Eigen::Vector3d v_o = bs.heave.rate * Eigen::Vector3d(std::sin(phi), 0.0, -std::cos(phi));
    const double expected = -s.force.dot(v_o - omega_w.cross(root)) - omega.dot(s.moment);
    EXPECT_NEAR(s.power, expected, 1e-10 * (1.0 + std::abs(expected))) << "step " << k;
    const double flapping_only = -omega_w.dot(s.moment - root.cross(s.force));
    largest_body_share = std::max(largest_body_share, std::abs(s.power - flapping_only));
  }
  // The body's share is not negligible here (the check is not vacuous).
  EXPECT_GT(largest_body_share, 0.05);
}

// The history carries the body's heave (m) and pitch (deg) of every logged step.
TEST(BodyMotion, HistoryCarriesTheBodysHeaveAndPitch) {
  Design d = test::rectangular_design(8.0, 0.3, 0.05);
  d.body.heave = {{0.02, 30.0, 1.0}};
  d.body.pitch.harmonics = {{6.0, -40.0, 2.0}};
  History h;
  FlappingMAV(d).simulate(&h);
  const std::vector<double> t = h.column("time_s"), heave = h.column("body_heave_m"),
                            pitch = h.column("body_pitch_deg");
  const double w = 2.0 * kPi * d.frequency_hz;
  for (std::size_t i = 0; i < t.size(); ++i) {
    EXPECT_NEAR(heave[i], 0.02 * std::sin(w * t[i] + 30.0 * kDeg), 1e-15);
    EXPECT_NEAR(pitch[i], 6.0 * std::sin(2.0 * w * t[i] - 40.0 * kDeg), 1e-12);
  }
}

}  // namespace
}  // namespace flapir
