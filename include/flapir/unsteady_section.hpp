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

#include "flapir/airfoil_polar.hpp"
#include "flapir/wagner.hpp"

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
  double cl = 0.0, cd = 0.0, cm_pitch_axis = 0.0;  // circulatory coefficients (table, transferred)
  double alpha_eff = 0.0;    // angle entering the table, rad
  bool out_of_range = false; // alpha_eff outside the polar
};

// The unsteady state of one blade element. Parameters are set once; advance() moves the state.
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
  double speed() const { return u_; }
  double alpha_geometric() const { return alpha_n_; }
  double alpha_unsteady() const { return alpha_us_; }
  const SectionParameters& parameters() const { return p_; }

  // Loads with finite-span induced angle `alpha_induced` (rad, reduces the angle of attack).
  SectionLoads loads(double alpha_induced) const;

 private:
  void update_kinematics(const SectionInput& in);
  void update_angles(double q_eff);  // alpha_unsteady and the wake angle from q_eff
  SectionParameters p_;
  double b_ = 0.0, a_ = 0.0, two_over_chord_ = 0.0;  // semichord, pitch-axis parameter, 2 / c
  SectionInput in_;
  double u_ = 0.0, inv_u_ = 0.0, alpha_n_ = 0.0, q_eq_ = 0.0, alpha_us_ = 0.0, alpha_wake_ = 0.0;
  WagnerState wagner_;
  bool started_ = false;
};

}  // namespace flapir
