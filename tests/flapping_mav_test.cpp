// Whole-vehicle checks of FlappingMAV: Wagner's step response through the 3-D pipeline, the
// steady lifting line against Glauert, sign and frame checks, mirror symmetry, energy
// bookkeeping, hover, and step / element convergence of a flapping case's averages.
#include "flapir/physics/flapping_mav.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <numbers>
#include <vector>

#include "fixtures.hpp"
#include "flapir/io/config_loader.hpp"
#include "flapir/physics/theory.hpp"
#include "flapir/physics/wagner.hpp"
#include "flapir/study/flapping_problem.hpp"

namespace flapir {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;

using test::rectangular_design;

// The default design's kinematics (Fritz & Long gull wing, thin airfoil).
Design flapping_design() {
  Design d = rectangular_design(11.0, 0.445, 0.076);
  d.frequency_hz = 6.366;
  WingKinematics& k = d.wings[0].kinematics;
  k.flap.harmonics = {{30.0, 0.0, 1.0}};
  k.pitch.mean_deg = -3.0 + 4.0;  // thin airfoil: add the NACA 83XX zero-lift angle roughly
  k.twist.harmonics = {{20.0, 90.0, 1.0}};
  return d;
}

std::size_t column(const History& h, const std::string& name) {
  for (std::size_t i = 0; i < h.columns.size(); ++i)
    if (h.columns[i] == name) return i;
  ADD_FAILURE() << "no column " << name;
  return 0;
}

// Impulsive start of a wing at alpha = 5 deg (Katz & Plotkin's case, V dt / c = 1/16), 2-D
// strips: the lift is 2 pi alpha phi(s) of the model's Wagner function (the default, accurate
// fit), rotated by the wake-induced angle alpha (1 - phi): exact to 1e-12 at every step.
TEST(FlappingMAV, ImpulsiveStartFollowsWagnerFunction_Exact) {
  Design d = rectangular_design(10.0, 1.0, 0.1);
  d.wings[0].kinematics.pitch.mean_deg = 5.0;
  d.simulation.finite_span = FiniteSpanMode::kNone;
  d.simulation.cycles = d.simulation.cycles_averaged = 1;
  d.simulation.steps_per_cycle = 400;  // dt = c / (16 V) at f = 4 Hz
  FlappingMAV mav(d);
  History h;
  mav.simulate(&h);
  const std::size_t t_col = column(h, "time_s"), l_col = column(h, "lift_N");
  const double q = 0.5 * 1.225 * 100.0, alpha = 5.0 * kDeg;
  for (std::size_t r = 0; r < h.rows(); ++r) {
    const double t = h.values[r * h.columns.size() + t_col];
    const double s = 2.0 * 10.0 * t / 0.1;
    const double phi = kAccurateWagner(s);
    const double expected = 2.0 * 1.0 * q * 0.1 * 2.0 * kPi * alpha * phi * std::cos(alpha * (1.0 - phi));
    EXPECT_NEAR(h.values[r * h.columns.size() + l_col] / expected, 1.0, 1e-12) << "s=" << s;
  }
}

// A planar rectangular wing of aspect ratio 8 held at 1 deg until the wake transient has gone
// (s = 800): C_L matches Glauert's series within 2e-5 (mirror mode, 80 cosine strips); the
// thesis's half-span mode is off by more than 10 %. (Small angle: the model tilts the section
// lift by the induced angle, a cos(alpha_i) - 1 ~ 1.4e-4 effect at 5 deg that linear theory
// leaves out.)
TEST(FlappingMAV, SteadyRectangularWingMatchesGlauert_AR8_Within2e5) {
  Design d = rectangular_design(10.0, 0.4, 0.1);  // both sides: span 0.8, AR 8
  d.wings[0].kinematics.pitch.mean_deg = 1.0;
  // Jones's Wagner function: its transient has gone by s = 800 (the accurate fit's slowest
  // term, like the exact function, still holds 7e-4 of the start there).
  d.simulation.wagner = WagnerModel::kJones;
  d.frequency_hz = 0.5;  // one cycle = 2 s = 400 semichords of travel
  d.simulation.steps_per_cycle = 200;
  d.simulation.cycles = 2;
  d.simulation.elements = 80;
  // The steady lifting line (the unsteady wake's approach to it, slower with the 1/u tail of its
  // shed-wake correction, is tested in trailing_wake_test).
  d.simulation.trailing_wake = TrailingWakeModel::kQuasiSteady;
  const double expected = theory::glauert_rectangular_slope(8.0, 2.0 * kPi) * 1.0 * kDeg;
  FlappingMAV mirror(d);
  const double cl_mirror = mirror.simulate().mean_coefficients.cl;
  EXPECT_NEAR(cl_mirror / expected, 1.0, 2e-5);
  d.simulation.finite_span = FiniteSpanMode::kHalfSpan;
  FlappingMAV half(d);
  const double cl_half = half.simulate().mean_coefficients.cl;
  std::printf("AR 8: C_L mirror %.6f, half span %.6f, Glauert %.6f\n", cl_mirror, cl_half, expected);
  EXPECT_GT(std::abs(cl_half / expected - 1.0), 0.10);
}

// A wing pitched nose-up lifts, nose-down pushes down; lift is antisymmetric in the pitch.
TEST(FlappingMAV, NoseUpPitchLiftsAndNoseDownPushesDown) {
  for (double pitch : {4.0, -4.0}) {
    Design d = rectangular_design(10.0, 0.3, 0.05);
    d.wings[0].kinematics.pitch.mean_deg = pitch;
    const Summary s = FlappingMAV(d).simulate();
    EXPECT_GT(s.mean.lift * pitch, 0.0) << "pitch " << pitch;
    EXPECT_LT(s.mean.thrust, 0.0) << "induced drag, pitch " << pitch;
  }
}

// A flapping (plunging) wing at zero pitch makes thrust, needs power, and converts it with an
// efficiency between 0 and 1; lift averages out.
TEST(FlappingMAV, FlappingWingMakesThrustWithEfficiencyBelowOne) {
  Design d = rectangular_design(10.0, 0.3, 0.05);
  d.frequency_hz = 10.0;
  d.wings[0].kinematics.flap.harmonics = {{20.0, 0.0, 1.0}};
  const Summary s = FlappingMAV(d).simulate();
  EXPECT_GT(s.mean.thrust, 0.0);
  EXPECT_GT(s.mean.power, 0.0);
  EXPECT_GT(s.efficiency, 0.0);
  EXPECT_LT(s.efficiency, 1.0);
  EXPECT_LT(std::abs(s.mean.lift), 0.05 * s.peak_lift);
  // Downstroke (tip moving down) pushes the wing up: lift there is positive.
  EXPECT_GT(s.downstroke.lift, 0.0);
  EXPECT_LT(s.upstroke.lift, 0.0);
}

// Sweeping: the simulated right wing alone has a side force, and the pair (with its mirror
// image) has none, nor rolling or yawing moments.
TEST(FlappingMAV, SweepingRightWingHasSideForceThatTheMirrorWingCancels) {
  Design d = rectangular_design(10.0, 0.3, 0.05);
  d.frequency_hz = 8.0;
  d.wings[0].kinematics.sweep.harmonics = {{25.0, 0.0, 1.0}};
  d.wings[0].kinematics.flap.harmonics = {{20.0, 90.0, 1.0}};
  d.wings[0].kinematics.pitch.mean_deg = 5.0;
  Wing right(d.wings[0], d.flight, d.frequency_hz, d.simulation);
  double max_side = 0.0;
  right.start(true, BodyState{});
  const double dt = 1.0 / (d.frequency_hz * 80);
  for (int k = 1; k < 160; ++k) max_side = std::max(max_side, std::abs(right.advance(k * dt, dt, true, BodyState{}).force.y()));
  EXPECT_GT(max_side, 1e-3);
  History h;
  const Summary s = FlappingMAV(d).simulate(&h);
  for (const char* c : {"Fy_N", "Mx_Nm", "Mz_Nm"}) {
    const std::size_t col = column(h, c);
    for (std::size_t r = 0; r < h.rows(); ++r) EXPECT_EQ(h.values[r * h.columns.size() + col], 0.0);
  }
  EXPECT_EQ(s.mean.fy, 0.0);
}

// Energy bookkeeping: with no pitch rate the element sum P = -sum(f . v + m . omega) must equal
// -omega . M_root for the rigid rotation omega = -Lambdadot z - betadot e_c0 of flap and sweep,
// with M_root the wing's moment about its root (1e-10 relative at every step).
TEST(FlappingMAV, PowerEqualsMinusAngularVelocityDotRootMoment) {
  Design d = test::offset_flap_sweep_design();
  const WingDesign& w = d.wings[0];
  Wing wing(w, d.flight, d.frequency_hz, d.simulation);
  PeriodicAngle flap(w.kinematics.flap, d.frequency_hz), sweep(w.kinematics.sweep, d.frequency_hz);
  wing.start(true, BodyState{});
  const double dt = 1.0 / (d.frequency_hz * 80);
  const Eigen::Vector3d root(0.02, 0.03, -0.01);
  for (int k = 1; k < 160; ++k) {
    const double t = k * dt;
    const WingStep s = wing.advance(t, dt, true, BodyState{});
    const MotionState b = flap.evaluate(t), l = sweep.evaluate(t);
    const Eigen::Vector3d e_c0(std::cos(l.value), -std::sin(l.value), 0.0);
    const Eigen::Vector3d omega = Eigen::Vector3d(0, 0, -l.rate) - b.rate * e_c0;
    const Eigen::Vector3d m_root = s.moment - root.cross(s.force);
    EXPECT_NEAR(s.power, -omega.dot(m_root), 1e-10 * std::abs(s.power) + 1e-14) << "t=" << t;
  }
}

// The history's spanwise lift, integrated over the strips of both wings, is the pair's lift
// at every step (to rounding, 1e-12), with the flapping axis inclined.
TEST(FlappingMAV, SpanwiseLiftIntegratesToThePairLift) {
  Design d = flapping_design();
  d.flight.axis_angle_deg = 8.0;
  FlappingMAV mav(d);
  History h;
  mav.simulate(&h);
  const std::size_t n = h.radii_m.size();
  ASSERT_EQ(n, static_cast<std::size_t>(d.simulation.elements));
  ASSERT_EQ(h.widths_m.size(), n);
  ASSERT_EQ(h.lift_per_span.size(), n * h.rows());
  const std::size_t lift = column(h, d.wings[0].name + ".lift_N");
  for (std::size_t k = 0; k < h.rows(); ++k) {
    double sum = 0.0;
    for (std::size_t i = 0; i < n; ++i) sum += h.lift_per_span[k * n + i] * h.widths_m[i];
    const double pair = h.values[k * h.columns.size() + lift];
    EXPECT_NEAR(2.0 * sum, pair, 1e-12 * (std::abs(pair) + 1.0)) << "row " << k;
  }
}

// Hover (V = 0): a sweeping, flipping wing runs, gives finite loads, uses the mean tip speed
// as reference speed, produces lift, and reports no propulsive efficiency.
TEST(FlappingMAV, HoverRunsWithTipSpeedReference) {
  Design d = rectangular_design(0.0, 0.05, 0.015);
  d.frequency_hz = 30.0;
  WingKinematics& k = d.wings[0].kinematics;
  k.sweep.harmonics = {{60.0, 0.0, 1.0}};
  // Pitch 90 - 45 cos: leading edge first in both strokes (the wing flips at stroke reversal).
  k.pitch.mean_deg = 0.0;
  k.pitch.harmonics = {{45.0, 90.0, 1.0}};
  d.simulation.finite_span = FiniteSpanMode::kMirror;
  const Summary s = FlappingMAV(d).simulate();
  EXPECT_TRUE(s.finite);
  const double tip_speed = 0.05 * 2.0 * kPi * 30.0 * 60.0 * kDeg * 2.0 / kPi;  // mean |Lambdadot| R
  EXPECT_NEAR(s.reference_speed / tip_speed, 1.0, 1e-3);
  EXPECT_TRUE(std::isfinite(s.mean_coefficients.cl));
  EXPECT_TRUE(std::isnan(s.efficiency));
  EXPECT_GT(std::abs(s.mean.lift), 0.0);
}

// The lifting line does not feed back into the shed-wake state, so running it on every cycle
// or on the averaged cycle only gives the same last cycle, to the lifting line's tolerance
// (1e-10; only its warm start differs): within 1e-8 relative.
TEST(FlappingMAV, LiftingLineOnlyInLoggedCyclesChangesNothing) {
  Design d = flapping_design();
  History all, last;
  d.simulation.cycles_averaged = 3;
  FlappingMAV(d).simulate(&all);
  d.simulation.cycles_averaged = 1;
  FlappingMAV(d).simulate(&last);
  const std::size_t cols = all.columns.size(), offset = (all.rows() - last.rows()) * cols;
  ASSERT_EQ(last.values.size() + offset, all.values.size());
  for (std::size_t i = 0; i < last.values.size(); ++i) {
    ASSERT_NEAR(last.values[i], all.values[offset + i], 1e-8 * (1.0 + std::abs(last.values[i])))
        << all.columns[i % cols];
  }
}

// Mean lift, thrust and power of the flapping case for each setting in `values` (applied by
// `set`); from the third setting on, each change must be at least `factor` times smaller than
// the change before it.
template <typename Setter>
void expect_contracting_changes(const char* what, const std::vector<int>& values, Setter set,
                                double factor) {
  double last[3] = {0, 0, 0}, last_diff[3] = {0, 0, 0};
  for (std::size_t v = 0; v < values.size(); ++v) {
    Design d = flapping_design();
    set(d.simulation, values[v]);
    const Summary s = FlappingMAV(d).simulate();
    const double now[3] = {s.mean.lift, s.mean.thrust, s.mean.power};
    for (int i = 0; i < 3; ++i) {
      const double diff = std::abs(now[i] - last[i]);
      if (v >= 2) {
        std::printf("%s %d: quantity %d change %.3e (previous %.3e)\n", what, values[v], i, diff,
                    last_diff[i]);
        EXPECT_LT(diff * factor, last_diff[i]) << what << " " << values[v] << " quantity " << i;
      }
      last_diff[i] = diff;
      last[i] = now[i];
    }
  }
}

// Averages of the flapping case converge with the time step: successive changes in mean lift,
// thrust and power (40 -> 80 -> 160 -> 320 steps per cycle) shrink by a factor >= 3
// (measured 3.3-4.0: second order). After 20 cycles: the impulsive start's effect decays like
// the Wagner function's slow tail (1 - phi ~ 1/s), and within the default 3 cycles its
// first-order start error still shows in the mean lift at the 1e-6 N level (contraction 2.2).
TEST(FlappingMAV, AveragesConvergeWithTimeStep) {
  expect_contracting_changes("steps", {40, 80, 160, 320},
                             [](SimulationSettings& s, int n) {
                               s.steps_per_cycle = n;
                               s.cycles = 20;
                             },
                             3.0);
}

// ... and with the element count (10 -> 20 -> 40 -> 80 cosine strips): factor >= 2.5
// (measured 3.8-4.0).
TEST(FlappingMAV, AveragesConvergeWithElementCount) {
  expect_contracting_changes("elements", {10, 20, 40, 80},
                             [](SimulationSettings& s, int n) { s.elements = n; }, 2.5);
}

// The shipped default design (XFOIL polar at Re 60,000, dynamic stall on) converges on
// every step at 20 strips (its setting) and at 50, with and without dynamic stall.
TEST(FlappingMAV, DefaultDesignConvergesOnEveryStepWithAndWithoutDynamicStall) {
  for (const bool dynamic_stall : {true, false}) {
    for (const int elements : {20, 50}) {
      Design d = io::load_design(std::string(FLAPIR_SOURCE_DIR) + "/configs/default_design.yaml").design;
      if (!dynamic_stall) d.wings[0].dynamic_stall = nullptr;
      d.simulation.elements = elements;
      const auto result = FlappingMAV(d).simulate();
      EXPECT_EQ(result.lifting_line_failures, 0) << elements << " strips, dynamic stall " << dynamic_stall;
    }
  }
}

// A Reynolds-number set whose polars are all the default design's polar gives that polar's
// results bit for bit, with dynamic stall (the set's model, parameters interpolated) and
// without: the set's lookups, brackets and parameter interpolation add nothing of their own.
TEST(FlappingMAV, ReynoldsSetOfOnePolarGivesThatPolarsResultsBitForBit) {
  for (const bool dynamic_stall : {true, false}) {
    Design single = io::load_design(std::string(FLAPIR_SOURCE_DIR) + "/configs/default_design.yaml").design;
    if (!dynamic_stall) single.wings[0].dynamic_stall = nullptr;
    Design set = single;
    WingDesign& w = set.wings[0];
    w.reynolds_set = std::make_shared<const ReynoldsPolarSet>(
        std::vector<ReynoldsPolar>{{3e4, w.airfoil}, {6e4, w.airfoil}, {1e5, w.airfoil}});
    if (dynamic_stall) {
      w.dynamic_stall_set = std::make_shared<const LeishmanBeddoesSet>(w.reynolds_set, std::vector<ParameterOverride>{});
      w.dynamic_stall = w.dynamic_stall_set->member(0);
    }
    History ha, hb;
    const Summary a = FlappingMAV(single).simulate(&ha), b = FlappingMAV(set).simulate(&hb);
    ASSERT_EQ(ha.values.size(), hb.values.size());
    for (std::size_t i = 0; i < ha.values.size(); ++i)
      ASSERT_EQ(ha.values[i], hb.values[i]) << ha.columns[i % ha.columns.size()] << " stall "
                                            << dynamic_stall << " row " << i / ha.columns.size();
    EXPECT_EQ(a.mean.thrust, b.mean.thrust);
  }
}

// The default design on XFOIL's NACA 8306 set (Re 30k-200k): its elements' Reynolds numbers lie
// inside the set, the lifting line converges on every step with and without dynamic stall, and
// the mean loads stay within 2 % of the single 60k polar's (the elements fly at Re 57k-75k).
TEST(FlappingMAV, DefaultDesignOnTheNaca8306ReynoldsSetConvergesNearItsSinglePolar) {
  for (const bool dynamic_stall : {true, false}) {
    Design d = io::load_design(std::string(FLAPIR_SOURCE_DIR) + "/configs/default_design.yaml").design;
    if (!dynamic_stall) d.wings[0].dynamic_stall = nullptr;
    const Summary single = FlappingMAV(d).simulate();
    FlappingMAV mav(test::on_naca8306_reynolds_set(d));
    const Summary s = mav.simulate();
    EXPECT_EQ(s.lifting_line_failures, 0) << "dynamic stall " << dynamic_stall;
    const PolarUse& use = mav.polar_use()[0];
    EXPECT_EQ(use.reynolds_outside_fraction, 0.0);
    EXPECT_GT(use.reynolds_min, 3e4);
    EXPECT_LT(use.reynolds_max, 1e5);
    EXPECT_NEAR(s.mean.lift / single.mean.lift, 1.0, 0.02) << "dynamic stall " << dynamic_stall;
    EXPECT_NEAR(s.mean.thrust / single.mean.thrust, 1.0, 0.02) << "dynamic stall " << dynamic_stall;
    EXPECT_NE(s.mean.lift, single.mean.lift);
    std::printf("dynamic stall %d: set lift %.5f N thrust %.5f N, single 60k polar %.5f / %.5f; Re %.0f - %.0f\n",
                dynamic_stall, s.mean.lift, s.mean.thrust, single.mean.lift, single.mean.thrust,
                use.reynolds_min, use.reynolds_max);
  }
}

// An invalid design is refused with the offending field named.
TEST(FlappingMAV, RefusesInvalidDesignNamingTheField) {
  Design d = rectangular_design(10.0, 0.3, -0.05);
  try {
    FlappingMAV mav(d);
    FAIL() << "accepted a negative chord";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("wings[0].geometry.root_chord"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace flapir

namespace flapir {
namespace {

// The default study's outputs are smooth where its optimisers had found jumps: the answers of
// four seeds of configs/default.yaml under earlier forms of the dynamic-stall model, each on a
// jump of its lift (2e-5 to 8e-4 N) made by one of the rules made continuous since (a vortex
// gone by its clock, one gone as the leading edge reattached, a vortex left by a tiny
// excursion holding the next one's clock and the feed, one at the end of its life when the
// leading edge separated again; leishman_beddoes.hpp, "Continuity"). At each, for each of the
// run's five variables, the forward and backward differences over 1e-6 of its range of the
// mean lift and thrust (N) and the peak power (W) agree within 5 % of the larger plus 1e-7
// (the lifting line's convergence; measured: within 5.2e-8; with the dynamic-stall model of
// commit c04439c two of the 60 comparisons fail, by up to 2.3e-6).
TEST(FlappingMAV, DefaultStudysOutputsAreSmoothWhereOptimaHadFoundJumps) {
  const Design base = io::load_design(std::string(FLAPIR_SOURCE_DIR) + "/configs/default_design.yaml").design;
  const char* paths[] = {"frequency_hz", "wings[0].kinematics.flap.amplitude_deg",
                         "wings[0].kinematics.twist.amplitude_deg",
                         "wings[0].kinematics.twist.phase_deg", "wings[0].kinematics.pitch.mean_deg"};
  const double ranges[] = {7.0, 35.0, 40.0, 120.0, 14.0};  // the run file's bounds
  const std::vector<std::vector<double>> optima = {
      {5.204117538623154, 40.41009327094871, 34.61217918447109, 81.60458524868288, -0.12326233852401121},
      {5.6369075673992315, 37.273825221402134, 34.27077847985835, 80.81772877354945, -0.22350778410951389},
      {5.557743718319872, 38.223282470933626, 35.08571516923644, 80.66261377230973, -0.1972235754978433},
      {5.830788478307867, 35.96788519865275, 34.01748397679827, 80.75466265617274, -0.2628189776265728}};
  const auto outputs = [&](const std::vector<double>& x) {
    Design d = base;
    std::string error;
    for (std::size_t i = 0; i < x.size(); ++i) EXPECT_TRUE(study::set_design_value(d, paths[i], x[i], &error)) << error;
    const Summary s = FlappingMAV(d).simulate();
    return std::vector<double>{s.mean.lift, s.mean.thrust, s.peak_power};
  };
  double worst = 0.0;
  for (const std::vector<double>& x : optima) {
    const std::vector<double> centre = outputs(x);
    for (std::size_t i = 0; i < x.size(); ++i) {
      std::vector<double> up = x, down = x;
      up[i] += 1e-6 * ranges[i];
      down[i] -= 1e-6 * ranges[i];
      const std::vector<double> above = outputs(up), below = outputs(down);
      for (std::size_t j = 0; j < centre.size(); ++j) {
        const double forward = above[j] - centre[j], backward = centre[j] - below[j];
        const double mismatch = std::abs(forward - backward);
        worst = std::max(worst, mismatch);
        EXPECT_LT(mismatch, 0.05 * std::max(std::abs(forward), std::abs(backward)) + 1e-7) << "optimum " << x[0] << " Hz, variable " << paths[i] << ", output " << j
                                  << ": forward " << forward << ", backward " << backward;
      }
    }
  }
  EXPECT_LT(worst, 1e-6);
}

}  // namespace
}  // namespace flapir
