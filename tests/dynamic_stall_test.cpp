// Leishman–Beddoes dynamic stall: its steady limit, its parameters, its refusals, and its loops
// against the two measured pitching cycles of tests/data/dynamic_stall/ (model.md §6).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "dynamic_stall_cases.hpp"
#include "flapir/physics/unsteady_section.hpp"

namespace {
using flapir::AirfoilPolar;
using flapir::DynamicStallError;
using flapir::LeishmanBeddoesAirfoil;
using flapir::LeishmanBeddoesArray;
using flapir::ParameterOverride;
namespace study = flapir::study;
constexpr double kDeg = std::numbers::pi / 180.0;

std::shared_ptr<const AirfoilPolar> naca0015() {
  return flapir::io::read_polar(flapir::test::dynamic_stall_data("NACA0015_static.dat"));
}

LeishmanBeddoesAirfoil derived_naca0015() { return LeishmanBeddoesAirfoil(naca0015(), {}); }

// Holds angle alpha for `steps` steps of reduced time ds; returns the last coefficients.
flapir::PolarPoint hold(LeishmanBeddoesArray& a, double alpha, int steps, double ds) {
  double cl = 0.0, cd = 0.0, cm = 0.0;
  a.start();
  for (int k = 0; k < steps; ++k) {
    if (k > 0) a.begin_step(&ds);
    a.update(&alpha, &cl, &cd, &cm);
  }
  return {cl, cd, cm, 0.0, false};
}

TEST(DynamicStall, SteadyFlowReproducesTheStaticTableAtEveryAngle) {
  // Attached, stalled, deep-stalled, beyond the cutout and reversed: after the lags have
  // decayed (200 semichords), the coefficients are the table's to rounding.
  const auto airfoil = std::make_shared<const LeishmanBeddoesAirfoil>(derived_naca0015());
  const auto polar = naca0015();
  for (const double deg : {-60.0, -16.0, -5.0, 0.5, 8.0, 14.0, 15.5, 19.0, 25.0, 40.0, 90.0, 170.0}) {
    LeishmanBeddoesArray a(1, airfoil);
    const flapir::PolarPoint got = hold(a, deg * kDeg, 400, 0.5);
    const flapir::PolarPoint want = polar->lookup(deg * kDeg);
    EXPECT_NEAR(got.cl, want.cl, 1e-9) << deg << " deg";
    EXPECT_NEAR(got.cd, want.cd, 1e-9) << deg << " deg";
    EXPECT_NEAR(got.cm, want.cm, 1e-9) << deg << " deg";
  }
}

TEST(DynamicStall, ParametersDerivedFromTheStaticTableMatchOpenFastsWhereTheyAreDefinedAlike) {
  const flapir::LeishmanBeddoesParameters p = derived_naca0015().parameters();
  // OpenFAST's NACA 0015 table: alpha0 0, Cn1 1.2345 (the static normal force at c_l,max,
  // 14 deg), Cd0 0.006 (the file's header: changed from the table's 0.0064), Cm0 0.
  EXPECT_NEAR(p.alpha0, 0.0, 1e-12);
  EXPECT_NEAR(p.Cd0, 0.0064, 1e-12);
  EXPECT_NEAR(p.Cm0, 0.0, 1e-12);
  // C_nalpha: the least-squares line of the steepest 6-deg window (5.89/rad); OpenFAST's
  // 5.299 is a fit over a wider range.
  EXPECT_NEAR(p.C_nalpha, 5.889, 1e-3);
  // alpha1: the static stall (c_l,max at 14 deg, as OpenFAST's table has it); Cn1: the static
  // normal force there, OpenFAST's 1.2345.
  EXPECT_NEAR(p.alpha1, 14.0 * kDeg, 1e-12);
  EXPECT_NEAR(p.alpha2, -p.alpha1, 1e-12);  // symmetric section
  EXPECT_NEAR(p.Cn1, 1.2345, 1e-4);
  EXPECT_NEAR(p.Cn2, -p.Cn1, 1e-12);
}

TEST(DynamicStall, ALowReynoldsPolarTakesAlpha0FromItsAttachedLineNotAFarZeroCrossing) {
  // XFOIL's NACA 8318 at Re 107,000 crosses c_l = 0 only at -14.25 deg, on a laminar-separation
  // plateau; its attached line (c_l 0.34 at -2.5 deg, 0.48 at -1 deg) meets zero near -6 deg.
  const LeishmanBeddoesAirfoil a(
      flapir::io::read_polar(std::string(FLAPIR_SOURCE_DIR) + "/configs/airfoils/naca8318_re107k.pol"), {});
  EXPECT_NEAR(a.parameters().alpha0, -6.31 * kDeg, 0.01 * kDeg);
  EXPECT_GT(a.parameters().C_nalpha, 5.0);
  EXPECT_NEAR(a.parameters().alpha1, 9.0 * kDeg, 1e-12);  // c_l,max 1.1077 at 9 deg
  // Below alpha0 its lift stays positive (the lower surface separates): Cn2 is Kirchhoff's
  // normal force where f falls to 0.7, just below alpha0.
  EXPECT_LT(a.parameters().Cn2, 0.0);
  EXPECT_GT(a.parameters().alpha2, -7.0 * kDeg);
}

TEST(DynamicStall, OverridesReplaceDerivedValuesInFileUnits) {
  const LeishmanBeddoesAirfoil a(naca0015(), {{"alpha1", 13.0}, {"Cn1", 1.1}, {"T_f0", 10.0}});
  EXPECT_NEAR(a.parameters().alpha1, 13.0 * kDeg, 1e-15);
  EXPECT_EQ(a.parameters().Cn1, 1.1);
  EXPECT_EQ(a.parameters().T_f0, 10.0);
  EXPECT_FALSE(a.derived("Cn1"));
  EXPECT_TRUE(a.derived("Cn2"));
}

void expect_refused(std::vector<ParameterOverride> o, const std::string& key, const std::string& text,
                    std::shared_ptr<const AirfoilPolar> polar = naca0015()) {
  try {
    LeishmanBeddoesAirfoil a(std::move(polar), std::move(o));
    ADD_FAILURE() << "accepted; expected a refusal of " << key;
  } catch (const DynamicStallError& e) {
    EXPECT_EQ(e.key(), key);
    EXPECT_NE(std::string(e.what()).find(text), std::string::npos) << e.what();
  }
}

TEST(DynamicStall, OutOfRangeParametersAreRefusedByName) {
  expect_refused({{"T_f0", -1.0}}, "T_f0", "must be > 0");
  expect_refused({{"T_VL", 0.0}}, "T_VL", "must be > 0");
  expect_refused({{"Cn1", 0.0}}, "Cn1", "must be > 0");
  expect_refused({{"Cn2", 0.3}}, "Cn2", "must be < 0");
  expect_refused({{"alpha1", 200.0}}, "alpha1", "inside the polar's range");
  expect_refused({{"alpha1", -3.0}}, "alpha1", "above alpha0");
  expect_refused({{"x_cp_bar", 1.5}}, "x_cp_bar", "[0, 1]");
  expect_refused({{"T_p", std::nan("")}}, "T_p", "finite");
  expect_refused({{"Tf0", 3.0}}, "Tf0", "unknown dynamic-stall parameter; expected one of: alpha0");
  expect_refused({{"A1", 0.3}}, "A1", "Wagner function");
}

TEST(DynamicStall, APolarWithoutStallSaysWhichParametersToSupply) {
  // XFOIL's inviscid NACA 8306: no stall inside -10..20 deg.
  const auto inviscid = flapir::io::read_polar(std::string(FLAPIR_SOURCE_DIR) + "/configs/airfoils/naca8306_inviscid.pol");
  expect_refused({}, "alpha1", "supply alpha1, alpha2, Cn1 and Cn2, or set dynamic_stall: none", inviscid);
  // The thin-airfoil polar has three rows: not enough near alpha0 for the slope.
  expect_refused({}, "C_nalpha", "supply C_nalpha",
                 std::make_shared<const AirfoilPolar>(AirfoilPolar::thin_airfoil()));
  // With the stall parameters given, the model runs on it (f = 1 throughout: attached flow).
  EXPECT_NO_THROW(LeishmanBeddoesAirfoil(
      inviscid, {{"alpha1", 15.0}, {"alpha2", -10.0}, {"Cn1", 1.5}, {"Cn2", -0.8}}));
}

TEST(DynamicStall, HoverAndReversedFlowStayFiniteAndTrialsHoldTheStates) {
  const auto airfoil = std::make_shared<const LeishmanBeddoesAirfoil>(derived_naca0015());
  LeishmanBeddoesArray a(1, airfoil);
  a.start();
  double cl = 0.0, cd = 0.0, cm = 0.0;
  // Through stall, to zero speed (ds = 0) at 90 deg, then reversed flow at 175 deg.
  const double angles[] = {5.0, 12.0, 20.0, 28.0, 35.0, 60.0, 90.0, 90.0, 175.0, 178.0, 10.0};
  const double steps[] = {0.3, 0.3, 0.3, 0.3, 0.3, 0.3, 0.0, 0.0, 0.2, 0.0, 0.3};
  for (std::size_t k = 0; k < std::size(angles); ++k) {
    if (k > 0) a.begin_step(&steps[k]);
    const double alpha = angles[k] * kDeg;
    const flapir::PolarPoint trial = a.coefficients_at(0, alpha + 0.01);
    a.update(&alpha, &cl, &cd, &cm);
    // A trial after the update sees the held states, as before it (update is idempotent).
    const flapir::PolarPoint again = a.coefficients_at(0, alpha + 0.01);
    EXPECT_EQ(trial.cl, again.cl);
    double cl2 = 0.0, cd2 = 0.0, cm2 = 0.0;
    a.update(&alpha, &cl2, &cd2, &cm2);
    EXPECT_EQ(cl, cl2);
    EXPECT_EQ(cm, cm2);
    EXPECT_TRUE(std::isfinite(cl) && std::isfinite(cd) && std::isfinite(cm)) << angles[k];
    EXPECT_TRUE(std::isfinite(trial.cl_slope));
  }
}

TEST(DynamicStall, TrialSlopeIsTheDerivativeOfTheTrialLift) {
  // The lifting line's Jacobian: dc_l/dalpha of coefficients_at, lags included, against a
  // central difference, along a pitch-up through stall and back (every regime of the model).
  const auto airfoil = std::make_shared<const LeishmanBeddoesAirfoil>(derived_naca0015());
  LeishmanBeddoesArray a(1, airfoil);
  a.start();
  double cl = 0.0, cd = 0.0, cm = 0.0;
  const double ds = 0.4, h = 1e-6;
  int checked = 0;
  for (int k = 0; k < 240; ++k) {
    if (k > 0) a.begin_step(&ds);
    const double alpha = (12.0 + 12.0 * std::sin(2.0 * std::numbers::pi * k / 120.0)) * kDeg;
    const double slope = a.coefficients_at(0, alpha).cl_slope;
    const double numeric = (a.coefficients_at(0, alpha + h).cl - a.coefficients_at(0, alpha - h).cl) / (2 * h);
    // Away from the table's rows (kinks of the linear interpolation), where both are defined.
    const double row_distance = std::remainder(alpha / kDeg, 1.0);
    if (std::abs(row_distance) > 0.01) {
      EXPECT_NEAR(slope, numeric, 1e-5 * (1.0 + std::abs(numeric))) << "step " << k;
      ++checked;
    }
    a.update(&alpha, &cl, &cd, &cm);
  }
  EXPECT_GT(checked, 200);

  // The first step holds the steady state at each trial angle itself: the trial lift is the
  // static table's, and so is the slope, through stall too (where f < 1: the held-state slope
  // returned before was 0.6 to 11 off at four of these angles).
  LeishmanBeddoesArray first(1, airfoil);
  first.start();
  for (const double deg : {-16.3, -9.6, 4.4, 14.7, 17.3, 21.6}) {
    const double alpha = deg * kDeg;
    const auto trial = first.coefficients_at(0, alpha);
    EXPECT_DOUBLE_EQ(trial.cl, airfoil->polar().lookup(alpha).cl) << deg;
    const double numeric =
        (first.coefficients_at(0, alpha + h).cl - first.coefficients_at(0, alpha - h).cl) / (2 * h);
    EXPECT_NEAR(trial.cl_slope, numeric, 1e-5 * (1.0 + std::abs(numeric))) << deg;
  }
}

TEST(DynamicStall, TrialLiftRisesWithTheAngleThroughAStallCycleOnARaggedLowReynoldsPolar) {
  // The lifting line needs c_l rising with the trial angle within a step. XFOIL's NACA 8306 at
  // Re 60,000 (the default design's polar) rises only 1.6/rad between -6 and -5.5 deg, next to
  // alpha0 (-5.83 deg), where Kirchhoff's inversion divides by alpha - alpha0: a separation
  // curve jumping there from row to row made c_l fall with the angle by up to 1.7/rad near
  // alpha0 while the flow reattached, and the lifting line stalled on 14 of 80 steps of the
  // default design. Pitching 8 +- 16 deg (through stall at 9.5 deg and back through alpha0),
  // every later step's trial c_l over +-5 deg around its angle does not fall.
  const auto airfoil = std::make_shared<const LeishmanBeddoesAirfoil>(
      flapir::io::read_polar(std::string(FLAPIR_SOURCE_DIR) + "/configs/airfoils/naca8306_re60k.pol"),
      std::vector<ParameterOverride>{});
  LeishmanBeddoesArray a(1, airfoil);
  a.start();
  const double ds = 0.15, d_alpha = 0.05 * kDeg;
  double cl = 0.0, cd = 0.0, cm = 0.0, steepest_fall = 0.0;
  for (int k = 0; k < 600; ++k) {
    if (k > 0) a.begin_step(&ds);
    const double alpha = (8.0 + 16.0 * std::sin(2.0 * std::numbers::pi * k / 200.0)) * kDeg;
    double last = a.coefficients_at(0, alpha - 5.0 * kDeg).cl;
    // (Not on the first step: it holds the steady state at each trial angle, the table.)
    for (int j = -99; j <= 100 && k > 0; ++j) {
      const double next = a.coefficients_at(0, alpha + j * d_alpha).cl;
      steepest_fall = std::min(steepest_fall, (next - last) / d_alpha);
      last = next;
    }
    a.update(&alpha, &cl, &cd, &cm);
  }
  EXPECT_GE(steepest_fall, 0.0);
}

// The cycle-mean loads are continuous in the motion: a vortex born or ended between two steps
// starts or stops at the crossing (see "Continuity" in the header), and a vortex whose C_n'
// barely passes Cn1 is weak. An optimiser moves the motion by
// less than a step's worth; with the vortex clock in whole steps, the loads jumped there
// (the default study's optima sat on such jumps). NACA 0015 with OpenFAST's parameters at a
// coarse 80 steps per cycle, 11 +- 5 deg to 14.3 +- 5 deg in steps of 0.02 deg, where the
// peak C_n' passes Cn1: each change of the cycle-mean c_l and c_m from one mean angle to the
// next is compared with the median change of its 9 neighbours. With the vortex clock and the
// separation lag's conditions in whole steps: up to 0.0051 (c_l) and 0.0016 (c_m) off; with
// the vortex continuous alone, 0.0014 and 0.0001; now 0.00011 and 0.00003.
// The cycle-mean c_l and c_m of a pitching section with dynamic stall, for mean angles
// first_deg, first_deg + step_deg, ... (count of them).
struct CycleMeans {
  std::vector<double> cl, cm;
};
CycleMeans cycle_means(study::PitchingAirfoilCase motion, const AirfoilPolar& polar,
                       const std::shared_ptr<const LeishmanBeddoesAirfoil>& airfoil,
                       double first_deg, double step_deg, int count) {
  CycleMeans means;
  for (int i = 0; i < count; ++i) {
    motion.mean_deg = first_deg + step_deg * i;
    const auto loop = study::simulate_pitching_airfoil(motion, study::SectionModel::kDynamicStall, polar, airfoil);
    double cl = 0.0, cm = 0.0;
    for (std::size_t k = 0; k + 1 < loop.size(); ++k) {  // (the last sample repeats the first)
      cl += loop[k].cl;
      cm += loop[k].cm;
    }
    means.cl.push_back(cl / static_cast<double>(loop.size() - 1));
    means.cm.push_back(cm / static_cast<double>(loop.size() - 1));
  }
  return means;
}

// The largest jump of a sequence: each change against the median of its 9 neighbours.
double worst_jump(const std::vector<double>& v) {
  std::vector<double> change;
  for (std::size_t i = 1; i < v.size(); ++i) change.push_back(v[i] - v[i - 1]);
  double worst = 0.0;
  for (std::size_t i = 0; i < change.size(); ++i) {
    const std::size_t from = i >= 4 ? i - 4 : 0, to = std::min(change.size(), i + 5);
    std::vector<double> near(change.begin() + static_cast<std::ptrdiff_t>(from),
                             change.begin() + static_cast<std::ptrdiff_t>(to));
    const auto middle = near.begin() + static_cast<std::ptrdiff_t>(near.size() / 2);
    std::nth_element(near.begin(), middle, near.end());
    worst = std::max(worst, std::abs(change[i] - *middle));
  }
  return worst;
}

TEST(DynamicStall, CycleMeanLoadsAreContinuousInTheMotionThroughStallOnset) {
  const auto cases = flapir::test::dynamic_stall_cases();
  const auto polar = flapir::test::static_table(cases[0]);
  const auto airfoil = std::make_shared<const LeishmanBeddoesAirfoil>(
      polar, flapir::test::openfast_parameters(cases[0]));
  study::PitchingAirfoilCase motion = cases[0].motion;
  motion.steps_per_cycle = 80;
  motion.amplitude_deg = 5.0;
  const CycleMeans means = cycle_means(motion, *polar, airfoil, 11.0, 0.02, 166);
  EXPECT_LT(worst_jump(means.cl), 0.0003);
  EXPECT_LT(worst_jump(means.cm), 0.0001);
}

// ... and through alpha0 on the default design's polar (XFOIL's NACA 8306 at Re 60,000,
// derived parameters), where Cn2 (-0.005) lies next to zero, so that C_n' passes Cn2 and
// C_n^pot passes 0 in the same steps: there the vortex lift of the sign opposite to its
// source was dropped at once, the attached load's share of growth turned on the sign of
// C_n^pot at the step's end, a vortex gone had its clock reset for its last share, and the
// feed's exception ignored the vortex's end within the step; the default study's optima sat
// on the jumps these made (lift 1.5e-4 N of 2.45 N). Section of the default design (chord
// 76 mm, 11 m/s, 6.366 Hz: k 0.138) pitching 6 deg about mean angles from -9 to -3 deg in
// steps of 0.02 deg, 80 steps per cycle. Measured: largest jump of c_l 6.3e-5, c_m 1.8e-5
// (with the four rules above as they were: 0.0013 and 0.00025).
TEST(DynamicStall, CycleMeanLoadsAreContinuousInTheMotionThroughZeroLift) {
  const auto polar =
      flapir::io::read_polar(std::string(FLAPIR_SOURCE_DIR) + "/configs/airfoils/naca8306_re60k.pol");
  const auto airfoil =
      std::make_shared<const LeishmanBeddoesAirfoil>(polar, std::vector<ParameterOverride>{});
  study::PitchingAirfoilCase motion;
  motion.chord = 0.076;
  motion.speed = 11.0;
  motion.frequency_hz = 6.366;
  motion.amplitude_deg = 6.0;
  motion.steps_per_cycle = 80;
  const CycleMeans means = cycle_means(motion, *polar, airfoil, -9.0, 0.02, 301);
  EXPECT_LT(worst_jump(means.cl), 1e-4);
  EXPECT_LT(worst_jump(means.cm), 3e-5);
}

// The measured loops. Tolerances: the figures this model reaches (results/validation/README.md
// has all of them), rounded up in the third decimal, so that a change for the worse fails;
// OpenFAST UnsteadyAero's best variant per case, run on the same two cases, gives the
// reference numbers in the comments.
study::LoopComparison run_case(const flapir::test::DynamicStallCase& c, bool supplied,
                               study::LoopFigures* figures) {
  const auto polar = flapir::test::static_table(c);
  const auto airfoil = std::make_shared<const LeishmanBeddoesAirfoil>(
      polar, supplied ? flapir::test::openfast_parameters(c) : std::vector<ParameterOverride>{});
  const auto loop = study::simulate_pitching_airfoil(c.motion, study::SectionModel::kDynamicStall,
                                                     *polar, airfoil);
  const study::LoopCycles model = study::split_cycles(loop, true);
  *figures = study::loop_figures(model);
  return study::compare_loops(model, flapir::test::measured_cycles(c));
}

TEST(DynamicStallValidation, Naca0015LoopWithOpenFastsParametersBeatsOpenFastOnLift) {
  const auto cases = flapir::test::dynamic_stall_cases();
  study::LoopFigures f;
  const study::LoopComparison with_openfast_parameters = run_case(cases[0], true, &f);
  // Reached: RMS c_l 0.145, c_m 0.043 (OpenFAST: 0.149, 0.038; the static table: 0.563,
  // 0.054); peak c_l 1.78 at 22.3 deg (OpenFAST 1.87; measured 2.04 at 23.1); loop area 12.1
  // deg (OpenFAST 12.6; measured 15.3). OpenFAST is closer on moment, peak and area.
  EXPECT_LT(with_openfast_parameters.rms_cl, 0.145);
  EXPECT_LT(with_openfast_parameters.rms_cm, 0.044);
  EXPECT_NEAR(f.peak_cl, 1.781, 0.005);
  EXPECT_NEAR(f.loop_area_deg, 12.10, 0.05);
  const study::LoopComparison derived = run_case(cases[0], false, &f);
  // Derived parameters (T_f0 = 3, T_V0 = 6, T_VL = 11 of Leishman & Beddoes): c_l half the
  // static table's error, c_m worse than the table's. (0.2527 and 0.0700 before the vortex's
  // onset and end became continuous, see the header; 0.2542 and 0.0703 since.)
  EXPECT_LT(derived.rms_cl, 0.255);
  EXPECT_LT(derived.rms_cm, 0.071);
}

TEST(DynamicStallValidation, S809LoopBeatsTheStaticTableOnLiftAndOpenFastOnMoment) {
  const auto cases = flapir::test::dynamic_stall_cases();
  study::LoopFigures f;
  // Static table: RMS c_l 0.364, c_m 0.043; OpenFAST 0.158, 0.061.
  const study::LoopComparison derived = run_case(cases[1], false, &f);
  EXPECT_LT(derived.rms_cl, 0.192);  // 0.1906 before the continuous onset, 0.1910 since
  EXPECT_LT(derived.rms_cm, 0.045);
  const study::LoopComparison supplied = run_case(cases[1], true, &f);
  EXPECT_LT(supplied.rms_cl, 0.177);
  EXPECT_LT(supplied.rms_cm, 0.054);
  // Peak c_l 1.37 (OpenFAST 1.36; measured 1.66 +- 0.30); loop area 7.9 deg (OpenFAST 7.5;
  // measured 10.9).
  EXPECT_NEAR(f.peak_cl, 1.371, 0.005);
  EXPECT_NEAR(f.loop_area_deg, 7.88, 0.05);
}

TEST(DynamicStallValidation, MeasuredFiguresMatchTheCaseTable) {
  // The loop splitting and figures, checked on the measurements themselves against the
  // issue's table (peak c_l, its angle, minimum c_m, loop area).
  const auto cases = flapir::test::dynamic_stall_cases();
  const auto naca = study::loop_figures(flapir::test::measured_cycles(cases[0]));
  EXPECT_NEAR(naca.peak_cl, 2.04, 0.005);
  EXPECT_NEAR(naca.peak_cl_alpha_deg, 23.1, 0.05);
  EXPECT_NEAR(naca.min_cm, -0.371, 0.0005);
  EXPECT_NEAR(naca.loop_area_deg, 15.3, 0.05);
  const study::LoopCycles s809 = flapir::test::measured_cycles(cases[1]);
  EXPECT_EQ(s809.rising.size(), 3u);  // 3.8 raw cycles: 3 complete
  const auto f = study::loop_figures(s809);
  EXPECT_NEAR(f.peak_cl, 1.66, 0.005);
  EXPECT_NEAR(f.peak_cl_spread, 0.30, 0.005);
  EXPECT_NEAR(f.peak_cl_alpha_deg, 23.3, 0.05);
  EXPECT_NEAR(f.min_cm, -0.338, 0.0005);
  EXPECT_NEAR(f.loop_area_deg, 11.0, 0.1);
}

}  // namespace
