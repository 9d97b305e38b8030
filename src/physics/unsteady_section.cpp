// Blade element: apparent mass + Wagner-lagged circulatory loads (model.md §2).
#include "flapir/unsteady_section.hpp"

#include <cmath>
#include <numbers>

#include "fast_math.hpp"

namespace flapir {

UnsteadySection::UnsteadySection(const SectionParameters& params)
    : p_(params),
      b_(0.5 * params.chord),
      a_(2.0 * params.pitch_axis - 1.0),
      two_over_chord_(2.0 / params.chord) {}

void UnsteadySection::update_kinematics(const SectionInput& in) {
  in_ = in;
  u_ = std::sqrt(in.w_c * in.w_c + in.w_n * in.w_n);
  inv_u_ = u_ > kSpeedFloor ? 1.0 / u_ : 0.0;
  // Unwrapped against the last step so that reversed flow does not make the wake input jump 2 pi.
  double alpha = detail::atan2(in.w_n, -in.w_c);
  if (started_) {  // at most one wrap per step
    constexpr double kPi = std::numbers::pi;
    while (alpha - alpha_n_ > kPi) alpha -= 2.0 * kPi;
    while (alpha - alpha_n_ < -kPi) alpha += 2.0 * kPi;
  }
  alpha_n_ = alpha;
  started_ = true;
  // Three-quarter-chord input on U alpha_eq (eqs. 3.14-3.15): q = U alpha_n + b (1/2 - a) alphadot.
  q_eq_ = u_ * alpha_n_ + b_ * (0.5 - a_) * in.alpha_rate;
}

void UnsteadySection::start(const SectionInput& in) {
  started_ = false;
  update_kinematics(in);
  wagner_.start(q_eq_);
  update_angles(wagner_.effective());
}

void UnsteadySection::update_angles(double q_eff) {
  if (u_ > kSpeedFloor) {
    alpha_us_ = q_eff * inv_u_;
    alpha_wake_ = (q_eq_ - q_eff) * inv_u_;  // angle induced by the shed wake
  } else {
    alpha_us_ = alpha_n_;
    alpha_wake_ = 0.0;
  }
}

void UnsteadySection::advance(const SectionInput& in, double dt) {
  const double u_last = u_;
  update_kinematics(in);
  // Reduced time s = (2/c) int U dt, trapezoidal (eq. 3.11).
  const double ds = 0.5 * (u_last + u_) * dt * two_over_chord_;
  update_angles(wagner_.advance(q_eq_, ds));
}

SectionLoads UnsteadySection::loads(double alpha_induced) const {
  SectionLoads out;
  const double rho = p_.density, c = p_.chord, b = b_, a = a_, u = u_;
  const double alpha_eff = alpha_us_ - alpha_induced;
  const PolarPoint pp = p_.polar->lookup(alpha_eff);
  const double q = 0.5 * rho * u * u;

  // Circulatory lift and drag (eqs. 3.39-3.41) on the effective relative wind: the relative
  // wind rotated by the wake- and span-induced angles.
  // alpha_dir = alpha_n - delta: rotate the known direction of the relative wind by delta.
  const double delta = alpha_wake_ + alpha_induced;
  const detail::SinCos rot = detail::sincos(delta);
  const double cos_n = u > kSpeedFloor ? -in_.w_c * inv_u_ : 1.0;
  const double sin_n = in_.w_n * inv_u_;
  const double sd = sin_n * rot.cos - cos_n * rot.sin;
  const double cd = cos_n * rot.cos + sin_n * rot.sin;
  const double lift_c = q * c * pp.cl, drag = q * c * pp.cd;

  // Apparent mass (eqs. 3.9-3.10, BAH 5-311/5-312 non-circulatory part), with
  // hddot + d(U alpha)/dt = d(w_n)/dt for a time-varying incident speed (eq. 3.17).
  const double k_am = std::numbers::pi * rho * b * b;
  const double l_nc = k_am * (in_.w_n_rate - b * a * in_.alpha_acc);
  const double m_nc = k_am * (b * a * in_.w_n_rate - 0.5 * u * b * in_.alpha_rate -
                              b * b * (0.125 + a * a) * in_.alpha_acc);

  // Table c_m is about the quarter chord: transfer to the pitch axis with the circulatory
  // normal-force coefficient on the same effective wind (model.md §2).
  const double cm_pa = pp.cm + (p_.pitch_axis - 0.25) * (pp.cl * cd + pp.cd * sd);

  out.f_c = lift_c * sd - drag * cd;
  out.f_n = lift_c * cd + drag * sd + l_nc;
  out.m_pitch_axis = q * c * c * cm_pa + m_nc;
  // Moment about the reference axis: M_ref = M_pa + (x_ref - x_p) c (e_c x f) . e_s.
  out.m_moment_axis = out.m_pitch_axis + (p_.moment_axis - p_.pitch_axis) * c * out.f_n;
  out.cl = pp.cl;
  out.cd = pp.cd;
  out.cm_pitch_axis = cm_pa;
  out.alpha_eff = alpha_eff;
  out.out_of_range = pp.out_of_range;
  return out;
}

}  // namespace flapir
