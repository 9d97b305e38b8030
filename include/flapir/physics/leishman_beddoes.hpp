// Dynamic stall per blade element: the Leishman–Beddoes model in its incompressible form, on
// top of the section's attached-flow indicial response (model.md §6).
//
// References
//  [1] J. G. Leishman, T. S. Beddoes, "A semi-empirical model for dynamic stall", J. American
//      Helicopter Society 34(3), 1989, pp. 3-17 (LB eqs. below are this paper's).
//  [2] J. G. Leishman, Principles of Helicopter Aerodynamics, 2nd ed., CUP 2006, §9.11-9.14.
//  [3] R. Damiani, G. Hayman, "The Unsteady Aerodynamics Module for FAST 8", NREL/TP-5000-66347,
//      2019 (OpenFAST UnsteadyAero: eqs. 1.x; its parameter names are used here).
//  [4] W. Sheng, R. A. M. Galbraith, F. N. Coton, "A modified dynamic stall model for low Mach
//      numbers", J. Solar Energy Engineering 130, 2008.
//
// Which variant, and why. Flapping micro air vehicles fly at Mach < 0.1, so the compressible
// indicial functions of [1] reduce to the incompressible ones the section already has: the
// attached-flow circulatory angle alpha_E is the section's Wagner-lagged three-quarter-chord
// angle (model.md §2, minus the lifting line's induced angle) and the impulsive loads are its
// apparent mass. On that input this file adds the three nonlinear stages of [1]:
//  1. pressure lag (LB eqs. 15-17): C_n' = C_n^pot - D_p, first-order lag T_p of the attached
//     normal force C_n^pot = C_nalpha (alpha_E - alpha0); alpha_f = C_n' / C_nalpha + alpha0;
//  2. trailing-edge separation (LB eqs. 18-21): Kirchhoff flow with the separation point
//     f' = f_static(alpha_f) from the inverted static table ([3] eq. 1.33, "Flookup"), lagged by
//     T_f into f''; normal force C_n^f = C_n,static(alpha_E) + C_n^pot (K(f'') - K(f_static)),
//     K(f) = ((1 + sqrt f) / 2)^2: LB eq. 19 wherever the table follows Kirchhoff's relation,
//     and the table exactly in steady flow everywhere (f clipped to 0 or 1: deep stall,
//     reversed flow); chordwise force with loss of leading-edge suction, C_c^f = C_c,static +
//     eta_e C_n^pot sin(alpha_E) (sqrt f'' - sqrt f_static) (LB eq. 20 in the same form); the
//     static parts enter through the table's own c_l, c_d, so that steady flow gives them
//     bit for bit;
//  3. leading-edge vortex (LB eqs. 22-24 in the form of [3] eqs. 1.47-1.57, OpenFAST's
//     Minnema-Pierce variant "UAMod 3"): the changes of the vortex source C_v = C_n^pot (1 -
//     K(f'')) feed the vortex lift C_n^v with decay T_V0 (eq. 1.47), except once the vortex
//     has passed the trailing edge (tau_v > T_VL) while the attached load still grows, when it
//     only decays (eq. 1.52); C_n^v acts while a vortex is tracked (eq. 1.53), from the step
//     C_n' passes the critical Cn1 (Cn2 below zero); like OpenFAST's it does not carry a sign
//     opposite to its source's into the next step (eq. 1.47's clip at 0, on both sides of
//     alpha0). A new vortex is shed after T_VL + T_sh, T_sh = 2 (1 - f'') / St_sh ([2] eq.
//     9.119), if the separation is still growing and the attached load C_n^pot still rising
//     (without that condition a vortex born at the top of a pitch cycle feeds negative vortex
//     lift on the way down, which no measurement shows); a vortex is forgotten 2 T_VL after
//     its birth once the leading edge has reattached. Its chordwise force is C_c^v = C_n^v
//     alpha_e (1 - tau_v / T_VL) (eq. 1.55), its centre of pressure travels aft, C_m^v =
//     -x_cp_bar (1 - cos(pi tau_v / T_VL)) C_n^v (LB eq. 25, [3] eq. 1.57); beyond the
//     trailing edge both follow these formulas to a chord downstream (tau_v = 2 T_VL, where
//     the moment has faded to 0) and are held there.
// The moment of the separated flow is the static c_m at the separation angle lagged with
// 0.1 T_f (alpha_f'' = alpha_f - D_alpha_f, the Minnema–Pierce form of [3] eqs. 1.43-1.44),
// exact in steady flow. The separation lag T_f = T_f0 / sigma follows the leading edge: with
// it separated (C_n' beyond Cn1 or Cn2), sigma = 2 while the trailing-edge separation point
// moves forward (f'' falling, [3] "TESF": the vortex hastens separation, [2] §9.13.4; [3]
// "sigma1" = 2 or 1.75) and sigma = 1/2 while it moves back (the separated shear layer delays
// reattachment, [3] sigma1 = 0.5); sigma = 1 once the leading edge is attached again. These
// choices were made on the two measured loops of tests/data/dynamic_stall
// (results/validation/README.md), each of OpenFAST's alternatives tried on top of the rest:
// its sigma1 schedule was worse on both loops; its sigma3 (T_V) schedule better on NACA 0015
// with OpenFAST's parameters (RMS C_L 0.141 against 0.146) but worse on S809 and with derived
// parameters; its vortex-time rules (no rising-load condition, no forgetting) worse on
// NACA 0015 and equal on S809; its linear separated-flow blend ("Pariya's change") worse on
// both; Gonzalez's Kirchhoff factor ((1 + 2 sqrt f) / 3)^2 (UAMod 2) worse on S809.
// Outside |alpha_E - alpha0| > UACutout the outputs blend linearly, over 5 deg,
// to the static table ([3] "UACutout"): hover and reversed flow stay finite and defined.
// Sheng et al.'s angle-based onset criterion [4] is not used: the Cn1 criterion keeps OpenFAST's
// parameters meaningful, so that tuned AeroDyn tables carry over.
//
// Continuity. The model's regime changes are events in time (C_n' passing Cn1 or Cn2, the
// vortex clock passing T_VL or 2 T_VL, the attached load turning), which a time-stepped model
// places at whole steps: a motion changed by a hair could move one by a step and the loads by
// that step's worth, or (C_n' just touching Cn1) switch a whole vortex and the C_n^v fed
// since the last one on or off; the shipped default study's optima sat on such jumps of its
// cycle-mean lift (0.25 %) and peak power (0.2 %). Here (FlapIR's own measures, not in [1]-[3];
// tests/dynamic_stall_test.cpp, "CycleMeanLoadsAreContinuous..."): a vortex born within a
// step starts at the crossing, interpolated linearly in C_n' (its clock at theta ds, theta
// the fraction of the step after it; it acts with weight theta in the next step); a vortex
// that has gone (2 T_VL, leading edge reattached) acts in the next step for the fraction of
// the step before that; the feed's exception (eq. 1.52) applies for the fraction of the step
// past T_VL times the fraction during which the attached load grew, the load's rate taken
// as a straight line through the last two steps' increments; and a vortex's weight grows with
// the farthest C_n' has gone beyond the critical value in its life, C_nalpha x 1 deg giving
// the full vortex (a leading edge that separates gradually); the separation lag's sigma takes
// the step's shares of the leading edge separated (from its crossings) and of f'' falling (its
// rate a line through its last two increments): sigma = 1 + w_le (1.5 w_sep - 0.5), which is
// 2, 1/2 and 1 where the flags are whole. Where alpha_E passes alpha0 (on cambered low-Reynolds
// polars Cn2 lies next to 0, so C_n' passes Cn2 there too; the default design's optima sat on
// these jumps once the ones above were gone): the vortex lift of the sign opposite to its
// source's fades out of the carried state over C_nalpha x 1 deg of source instead of being
// dropped at once; the attached load's share of growth takes C_n^pot's sign change within
// the step (a straight line between the step's ends); a vortex gone keeps its final clock for
// its last share (its chordwise force at its final travel, not at the leading edge); and the
// feed's exception ends where the vortex does within the step, predicted from the held state
// (clock, and C_n' extrapolated by the last increment of C_n^pot), so that c_l stays smooth in
// the trial angle. A weak vortex (one whose C_n' barely passed the critical value) holds that
// exception back only in proportion to its strength, and when the leading edge separates again
// while a vortex is tracked, the tracked one goes on in proportion to its strength and to the
// share of the step before its clock passes 2 T_VL, the new separation's clock taking the rest
// (else a vortex left by a tiny excursion held the clock of the next real one, 1 semichord
// early on the default design). On the two measured loops at 720 steps per cycle these move the RMS errors
// by at most 0.0015 (results/validation). What remains discrete: whether the load still rises
// when a new vortex is due (the single-vortex model restarts its clock).
//
// On a Reynolds-number set (LeishmanBeddoesSet) every polar has its own parameters; an element
// takes them interpolated linearly in log Re with its coefficients' weight (polar_set.hpp), and
// its static and separation tables at its bracket, for the step.
//
// Recurrences are the mid-point ones of [1] (eq. 16 form): D_n = D_{n-1} E + (x_n - x_{n-1})
// sqrt(E), E = exp(-ds / T), with ds = 2 U dt / c the reduced-time step of the section (varying
// incident speed included); ds = 0 (zero speed) holds every state.
#pragma once

#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "flapir/physics/airfoil_polar.hpp"
#include "flapir/physics/polar_set.hpp"

namespace flapir {

// The parameters a blade element on a Reynolds-number set takes interpolated between two
// polars (all that the model reads; see LeishmanBeddoesArray).
#define FLAPIR_LB_INTERPOLATED(X)                                                             \
  X(alpha0) X(C_nalpha) X(Cn1) X(Cn2) X(T_f0) X(T_V0) X(T_p) X(T_VL) X(St_sh) X(x_cp_bar) \
  X(eta_e) X(UACutout)

// Model parameters under OpenFAST UnsteadyAero's names ([3] Table; airfoil file of AeroDyn).
// Angles in rad here (degrees in design files); time constants in semichords of travel.
struct LeishmanBeddoesParameters {
  double alpha0 = 0.0;     // zero-lift angle
  double alpha1 = 0.0;     // positive stall angle (OpenFAST: where f falls to 0.7 above alpha0)
  double alpha2 = 0.0;     // negative stall angle (where f falls to 0.7 below alpha0)
  double C_nalpha = 0.0;   // attached normal-force slope, 1/rad
  double Cn1 = 0.0;        // critical (lagged) normal force for leading-edge separation, > 0
  double Cn2 = 0.0;        // its counterpart at negative angles, < 0
  double T_f0 = 3.0;       // trailing-edge separation lag
  double T_V0 = 6.0;       // vortex-lift decay
  double T_p = 1.7;        // pressure (boundary-layer) lag
  double T_VL = 11.0;      // vortex travel over the chord
  double St_sh = 0.19;     // Strouhal number of vortex shedding
  double x_cp_bar = 0.2;   // vortex centre-of-pressure travel, fraction of chord
  double eta_e = 1.0;      // recovery factor of leading-edge suction
  double Cd0 = 0.0;        // drag at zero lift
  double Cm0 = 0.0;        // moment at zero lift (quarter chord, nose-up)
  double UACutout = 0.7853981633974483;  // 45 deg: blend to static beyond |alpha - alpha0|
};

// A parameter value given by the user (design file), by name, in file units (angles in deg).
struct ParameterOverride {
  std::string name;
  double value = 0.0;
};

// The names that can be overridden, in the order above.
const std::vector<std::string>& leishman_beddoes_parameter_names();

// A parameter the model cannot use or cannot derive: `key` is the parameter's name (empty for
// the polar as a whole), `message` says what is wrong and what to supply.
class DynamicStallError : public std::runtime_error {
 public:
  DynamicStallError(std::string key, const std::string& message)
      : std::runtime_error(message), key_(std::move(key)) {}
  const std::string& key() const { return key_; }

 private:
  std::string key_;
};

// The airfoil as the model sees it, immutable and shared by every element that uses it: the
// parameters (derived from the static polar, then the overrides applied) and the static
// separation curve f(alpha) with the static normal and chordwise forces on the polar's angles.
class LeishmanBeddoesAirfoil {
 public:
  // Derives every parameter from `polar` (see derive below), applies `overrides` and checks
  // the result. Throws DynamicStallError naming the parameter for an unknown name, a value out
  // of range (negative time constants, Cn1 <= 0, Cn2 >= 0, alpha1/alpha2 outside the polar or
  // on the wrong side of alpha0), and a polar that cannot give a parameter that was not
  // supplied (no zero lift, no stall inside its range, too few points near alpha0).
  LeishmanBeddoesAirfoil(std::shared_ptr<const AirfoilPolar> polar,
                         std::vector<ParameterOverride> overrides);

  const LeishmanBeddoesParameters& parameters() const { return p_; }
  // The overrides as given (for writing a design back).
  const std::vector<ParameterOverride>& overrides() const { return overrides_; }
  const AirfoilPolar& polar() const { return *polar_; }
  // Static separation curve f_static(alpha) at the polar's angles, in the cl column (cd, cm
  // unused, 0); linear interpolation, held at the ends.
  const AirfoilPolar& separation() const { return separation_; }
  // Whether each parameter was derived (true) or given (false), in names order.
  bool derived(const std::string& name) const;

 private:
  std::shared_ptr<const AirfoilPolar> polar_;
  std::vector<ParameterOverride> overrides_;
  LeishmanBeddoesParameters p_;
  AirfoilPolar separation_;
};

// Dynamic stall on a Reynolds-number set (flapir/physics/polar_set.hpp): each polar's
// parameters derived from it as for one polar, with the same overrides on every one, and its
// separation curve on the set's common angle grid (held at its ends beyond the polar's range).
// An element interpolates the parameters linearly in log Re between the two polars of its
// bracket, with the weight of the coefficients, so that the model and the static tables it
// departs from are those of one Reynolds number.
class LeishmanBeddoesSet {
 public:
  // Throws DynamicStallError as LeishmanBeddoesAirfoil does for any polar, the message naming
  // the polar.
  LeishmanBeddoesSet(std::shared_ptr<const ReynoldsPolarSet> polars,
                     std::vector<ParameterOverride> overrides);
  const ReynoldsPolarSet& polars() const { return *polars_; }
  // Polar j's model (its parameters, derived or given).
  const std::shared_ptr<const LeishmanBeddoesAirfoil>& member(std::size_t j) const {
    return members_[j];
  }
  // The separation curves on the common grid, stacked like polars().table().
  PolarTable separation_table() const { return separation_.table(); }

 private:
  std::shared_ptr<const ReynoldsPolarSet> polars_;
  std::vector<std::shared_ptr<const LeishmanBeddoesAirfoil>> members_;
  StackedPolars separation_;
};

namespace detail {
// One element's states after a step (LeishmanBeddoesArray holds them as arrays): the attached
// normal force and its pressure-lag deficiency, f' and its deficiency, alpha_f and its
// deficiency, the vortex source C_v, vortex normal force and time (semichords; negated when
// the vortex went in this step, for its last share in the next; 0 without a vortex), f'', and
// the step's flow regime (leading edge separated as a flag, 1 or 0; the shares of the step with
// f'' falling and with the attached load growing), which the next step uses; the step's
// increments of the attached normal force and of f'', the vortex's weight and the leading
// edge's share of separation in the next step, and the farthest C_n' has gone beyond the
// critical value in the vortex's life (see "Continuity").
struct LeishmanBeddoesState {
  double cn_pot, d_p, f_p, d_f, alpha_f, d_alpha_f, c_v, cn_v, tau_v, f_pp;
  double le_separated, separating, loading;
  double d_cn_pot, vortex_weight, excursion, le_weight, d_f_pp;
};
}  // namespace detail

// The dynamic-stall states of a set of blade elements that share one airfoil, advanced
// together. Life cycle per run: start() (impulsive start: every state at the steady value of
// the first step's angle), then per step begin_step(ds) with the step's reduced-time
// increments, any number of coefficients_at() trial evaluations (the lifting line), and one
// update() with the step's final angles, which writes the outputs. The states of the last
// completed step are held through a step's trials; update() is idempotent within a step.
// Allocates nothing after construction.
class LeishmanBeddoesArray {
 public:
  LeishmanBeddoesArray() = default;
  LeishmanBeddoesArray(std::size_t n, std::shared_ptr<const LeishmanBeddoesAirfoil> airfoil);
  // On a Reynolds-number set: set_reynolds() gives each element's bracket before every step.
  LeishmanBeddoesArray(std::size_t n, std::shared_ptr<const LeishmanBeddoesSet> set);

  bool enabled() const { return airfoil_ != nullptr || set_ != nullptr; }
  // On a set: each element's Reynolds bracket for the coming step (its owner's, read until
  // the next call); call before start() and every begin_step(). Interpolates the parameters.
  void set_reynolds(const ReynoldsBrackets& brackets);
  std::size_t size() const { return n_; }
  void start();
  // Commits the last update() and takes the reduced-time increments ds (size(), >= 0).
  void begin_step(const double* ds);
  // c_l of element i at trial circulatory angle alpha_e (rad), states held, with its slope
  // dc_l/dalpha (through the lags too) for the lifting line's Newton iteration; c_d and c_m
  // are not computed (0). On the first step (the steady state at the trial angle itself):
  // the static table's c_l and slope.
  PolarPoint coefficients_at(std::size_t i, double alpha_e) const;
  // c_l and dc_l/dalpha of every element at trial angles alpha_e (size()), as coefficients_at
  // (one vectorised loop: the lifting line's evaluation).
  void lift_all(const double* alpha_e, double* cl, double* slope) const;
  // Final coefficients of every element at angles alpha_e (rad, size()), into cl, cd, cm
  // (quarter chord), and the step's new states (committed by the next begin_step). Returns
  // how many angles left the static polar.
  int update(const double* alpha_e, double* cl, double* cd, double* cm);

 private:
  // Per-element states, one array per field of detail::LeishmanBeddoesState.
  struct States {
    std::vector<double> cn_pot, d_p, f_p, d_f, alpha_f, d_alpha_f, c_v, cn_v, tau_v, f_pp;
    std::vector<double> le_separated, separating, loading;
    std::vector<double> d_cn_pot, vortex_weight, excursion, le_weight, d_f_pp;
    void assign(std::size_t n);
  };
  // On a set, per element: the interpolated parameters the model uses (one array per
  // FLAPIR_LB_INTERPOLATED field).
  struct ElementParameters {
#define FLAPIR_LB_DECLARE(f) std::vector<double> f;
    FLAPIR_LB_INTERPOLATED(FLAPIR_LB_DECLARE)
#undef FLAPIR_LB_DECLARE
    void assign(std::size_t n);
  };
  // Element i's parameters (the airfoil's, or on a set its interpolated ones).
  LeishmanBeddoesParameters parameters(std::size_t i) const;
  // Element i's static and separation tables (on a set: at its bracket).
  BracketTable static_table(std::size_t i) const;
  BracketTable separation_table(std::size_t i) const;
  // Element i's held state (after the first step).
  detail::LeishmanBeddoesState held(std::size_t i) const;
  // The first step: holds the steady state at each element's angle alpha_e (and its T_f factor).
  void hold_steady(const double* alpha_e);
  // Runs body(airfoil) as a vectorised body (detail::run_vectorised), `airfoil` the elements'
  // view of the polar (see the .cpp): one polar's parameters and tables, or on a set each
  // element's interpolated parameters and its bracket (set_reynolds()'s). Returns body's value.
  template <class Body>
  auto on_airfoil(const Body& body) const;
  // The element loop of lift_all (kTrial) and update (see the .cpp).
  template <bool kTrial>
  int step_elements(const double* alpha_e, double* cl, double* slope, double* cd, double* cm,
                    States* next) const;
  template <bool kTrial, class Airfoil>
  int element_loop(const Airfoil& airfoil, const double* alpha_e, double* cl, double* slope,
                   double* cd, double* cm, States* next) const;
  std::size_t n_ = 0;
  std::shared_ptr<const LeishmanBeddoesAirfoil> airfoil_;  // one polar, or
  std::shared_ptr<const LeishmanBeddoesSet> set_;          // a Reynolds-number set
  // The airfoil's tables, or the set's stacked ones (valid while it lives).
  PolarTable polar_table_{}, separation_table_{};
  ElementParameters element_;                   // on a set
  const ReynoldsBrackets* brackets_ = nullptr;  // on a set: the last set_reynolds()'s
  States held_, next_;
  // Per step: ds, sqrt(exp(-ds / T)) for T_p, T_f (of the held state) and T_V0, -ds / (2 T_f0)
  // (from which the first step's T_f factor follows its steady held state), and the share of
  // the step that feeds the vortex lift (of the held state, as the T_f factor).
  std::vector<double> ds_, e_p_, e_f_, e_v_, f_exponent_, feed_;
  bool first_ = true;      // the next update is the first step's
  bool updated_ = false;   // update() ran since begin_step
};

}  // namespace flapir
