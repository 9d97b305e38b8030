// One blade element: 2-D unsteady thin-airfoil theory by indicial response (model.md §2).
//
// References
//  [1] R. L. Bisplinghoff, H. Ashley, R. L. Halfman, Aeroelasticity, Addison-Wesley 1955,
//      §5-6 (BAH eqs. 5-311, 5-312: Theodorsen's lift and moment about the elastic axis).
//  [2] J. G. Leishman, Principles of Helicopter Aerodynamics, 2nd ed., 2006, pp. 333-342.
//  [3] Klingebiel (thesis), eqs. 3.8-3.32, 3.39-3.42.
//
// Section frame: e_c along the chord toward the leading edge, e_n normal toward the upper
// surface, e_s = e_c x e_n along the span. Conventions of [1]: angle nose-up positive, lift
// along +e_n positive, moment about the pitch axis nose-up (about +e_s) positive,
// b = c / 2, a = 2 x_p - 1 (pitch axis aft of midchord, in semichords).
#pragma once

#include <memory>
#include <vector>

#include "flapir/physics/airfoil_polar.hpp"
#include "flapir/physics/leishman_beddoes.hpp"
#include "flapir/physics/lifting_line.hpp"
#include "flapir/physics/polar_set.hpp"
#include "flapir/physics/wagner.hpp"

namespace flapir {

// Below this relative speed (m/s) a section's angle of attack is taken as geometric and its
// induced angle as zero: the dynamic pressure, and with it every circulatory load, vanishes.
inline constexpr double kSpeedFloor = 1e-9;

// Section parameters, fixed for a run.
struct SectionParameters {
  double chord = 0.0;        // c, m
  double pitch_axis = 0.25;  // x_p, fraction of chord aft of the leading edge
  double moment_axis = 0.25; // chordwise position for the reported moment
  double density = 1.225;    // rho, kg/m^3
  const AirfoilPolar* polar = nullptr;  // not owned; outlives the section
  // A Reynolds-number set (not owned; outlives the section), or null: `polar` at every
  // Reynolds number. With a set, the coefficients interpolate by Re = rho U c / viscosity.
  const ReynoldsPolarSet* reynolds_set = nullptr;
  double viscosity = 1.789e-5;  // mu, Pa s
  // Dynamic stall on `polar` (its polar() is the same table), or null: the circulatory
  // coefficients are then the static polar's at the effective angle.
  std::shared_ptr<const LeishmanBeddoesAirfoil> dynamic_stall;
  // With `reynolds_set`: dynamic stall on its polars (`dynamic_stall` is then ignored), or null.
  std::shared_ptr<const LeishmanBeddoesSet> dynamic_stall_set;
  // The Wagner function of the circulatory lag (model.md §2).
  WagnerFunction wagner = kAccurateWagner;
};

// Kinematic input of one step: air velocity relative to the pitch-axis point, in the section
// frame (the spanwise component plays no part), its rate, and the section's rotation.
struct SectionInput {
  double w_c = 0.0;         // relative air velocity along e_c, m/s (negative in forward flight)
  double w_n = 0.0;         // relative air velocity along e_n, m/s (= U alpha + hdot, small angles)
  double w_n_rate = 0.0;    // d(w_n)/dt in the rotating section frame, m/s^2 (= hddot + d(U alpha)/dt)
  double alpha_rate = 0.0;  // section rotation rate about +e_s (nose-up), rad/s
  double alpha_acc = 0.0;   // its time derivative, rad/s^2
};

// Loads per unit span of one step, in the section frame.
struct SectionLoads {
  double f_c = 0.0;          // force along e_c, N/m
  double f_n = 0.0;          // force along e_n (circulatory + apparent mass), N/m
  double m_pitch_axis = 0.0; // moment about the pitch axis, +e_s, N m/m
  double m_moment_axis = 0.0;// moment about the moment-reference axis, +e_s, N m/m
  double cl = 0.0, cd = 0.0, cm_pitch_axis = 0.0;  // circulatory coefficients (table or
                                                   // dynamic stall; c_m transferred)
  double alpha_eff = 0.0;    // angle entering the table, rad
  bool out_of_range = false; // alpha_eff outside the polar
};

// Kinematic inputs of a wing's elements for one step: one array per SectionInput field
// (structure of arrays, so that the element loop vectorises).
struct SectionInputArrays {
  std::vector<double> w_c, w_n, w_n_rate, alpha_rate, alpha_acc;
};

// Loads per unit span of a wing's elements at one step: one array per SectionLoads field.
struct SectionLoadArrays {
  std::vector<double> f_c, f_n, m_pitch_axis, m_moment_axis, cl, cd, cm_pitch_axis, alpha_eff;
};

// The unsteady state of a set of blade elements (one wing's strips) with a common pitch axis,
// moment axis, density and polar, advanced together. Element i's arithmetic is that of the
// model for one element (model.md §2) and does not depend on the others; the loops are
// branch-free so that the compiler vectorises them, and allocate nothing.
// Usage per step: fill inputs(), call start() (first step) or advance(dt), then compute_loads()
// once with the step's final induced angles (with dynamic stall, the states it records are
// those the next step starts from; lift_all() trials in between hold them).
class SectionArray final : public SectionLiftCurves {
 public:
  SectionArray() = default;
  // Elements with chords `chords` (m, > 0); `common` gives the other parameters (its chord is
  // ignored). The polar is not owned and must outlive the array.
  SectionArray(const std::vector<double>& chords, const SectionParameters& common);

  std::size_t size() const { return chord_.size(); }
  // The kinematics of the next step, to be written by the caller (arrays of size()).
  SectionInputArrays& inputs() { return in_; }
  const SectionInputArrays& inputs() const { return in_; }

  // Impulsive start at t = 0 with the current inputs (Wagner state at phi(0)).
  void start();
  // Advances the shed-wake state by dt (s) to the current inputs (thesis eqs. 3.11, 3.26).
  void advance(double dt);
  // Loads with finite-span induced angles `alpha_induced` (size(), rad, reducing the angle of
  // attack) and the effective wind's speed over the 2-D one, `speed_ratio` (size(), > 0; 1 for
  // the quasi-steady lifting line, LiftingLine::solve's for the unsteady wake: the
  // circulatory loads go with its square), written into loads(); returns how many effective
  // angles left the polar.
  int compute_loads(const double* alpha_induced, const double* speed_ratio);
  const SectionLoadArrays& loads() const { return loads_; }
  // Circulatory c_l and slope of the first n elements at trial effective angles (rad) this
  // step: the static polar's, or dynamic stall's with its states held (the lifting line's lift
  // curves).
  void lift_all(std::size_t n, const double* alpha_eff, double* cl, double* slope) const override;
  // Dynamic-stall states of the last compute_loads() (valid when dynamic_stall() is enabled).
  const LeishmanBeddoesArray& dynamic_stall() const { return stall_; }

  // Per element, at the last step: relative speed in the section plane U (m/s), geometric
  // angle alpha_n (rad, unwrapped: continuous across reversed flow), and the unsteady
  // (wake-lagged) three-quarter-chord angle alpha_unsteady (rad).
  const double* speed() const { return u_.data(); }
  // With a Reynolds-number set: each element's Reynolds number at the last step, and how many
  // lay outside the set's Reynolds range (held at its first or last polar).
  const double* reynolds() const { return reynolds_.data(); }
  int reynolds_outside() const { return reynolds_outside_; }
  // Each element's reduced-time step of the last advance(), 2/c int U dt (0 after start()).
  const double* reduced_time_step() const { return ds_.data(); }
  const double* alpha_geometric() const { return alpha_n_.data(); }
  const double* alpha_unsteady() const { return alpha_us_.data(); }

 private:
  void update_kinematics(bool first);  // speed, angle and three-quarter-chord input
  SectionParameters common_;
  double a_ = 0.0;                                  // pitch-axis parameter a = 2 x_p - 1
  std::vector<double> chord_, b_, two_over_chord_;  // chord, semichord, 2 / c
  SectionInputArrays in_;
  // State: speed and its inverse (0 below kSpeedFloor), geometric angle, input U alpha_eq,
  // Wagner deficiency functions and last input, unsteady and wake-induced angles.
  std::vector<double> u_, inv_u_, alpha_n_, q_eq_, wagner_q_;
  std::vector<double> wagner_x_[kMaxWagnerTerms];  // deficiency per Wagner term
  std::vector<double> alpha_us_, alpha_wake_;
  // Work: the last step's speed; rotation of the relative wind by delta = wake- plus
  // span-induced angle.
  std::vector<double> u_last_, delta_, sin_delta_, cos_delta_;
  std::vector<double> ds_, cm_quarter_;  // reduced-time step; c_m about the quarter chord
  LeishmanBeddoesArray stall_;
  SectionLoadArrays loads_;
  // With a Reynolds-number set, per element: Re and its bracket in the set's table; and the
  // step's count outside the Re range.
  std::vector<double> reynolds_;
  ReynoldsBrackets brackets_;
  int reynolds_outside_ = 0;
};

// One blade element: a SectionArray of size one, for 2-D studies and tests.
class UnsteadySection {
 public:
  UnsteadySection() = default;
  explicit UnsteadySection(const SectionParameters& params);

  // Impulsive start at t = 0 with the given kinematics (Wagner state at phi(0)).
  void start(const SectionInput& in);
  // Advances the shed-wake state by dt (s) to the kinematics `in` (thesis eqs. 3.11, 3.26).
  void advance(const SectionInput& in, double dt);

  // Relative speed in the section plane U (m/s), geometric angle alpha_n (rad), and the
  // unsteady (wake-lagged) three-quarter-chord angle alpha_unsteady (rad) of the last step.
  double speed() const { return elements_.speed()[0]; }
  double alpha_geometric() const { return elements_.alpha_geometric()[0]; }
  double alpha_unsteady() const { return elements_.alpha_unsteady()[0]; }
  const SectionParameters& parameters() const { return params_; }

  // Loads with finite-span induced angle `alpha_induced` (rad, reduces the angle of attack).
  SectionLoads loads(double alpha_induced);

 private:
  void set_input(const SectionInput& in);
  SectionParameters params_;
  SectionArray elements_;
};

}  // namespace flapir
