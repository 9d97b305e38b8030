// Wagner's indicial lift function and its O(1) recurrence (model.md §2).
//
// References
//  [1] R. T. Jones, "Operational treatment of the nonuniform lift theory", NACA Report 667, 1940.
//  [2] J. G. Leishman, Principles of Helicopter Aerodynamics, 2nd ed., CUP 2006, pp. 333-336.
//  [3] Klingebiel (thesis, ../shared/seed), eqs. 3.16-3.26.
#pragma once

#include <cmath>

#include "flapir/physics/detail/fast_math.hpp"

namespace flapir {

// Jones's two-term approximation phi(s) = 1 - A1 exp(-b1 s) - A2 exp(-b2 s) [1].
inline constexpr double kWagnerA1 = 0.165;
inline constexpr double kWagnerB1 = 0.0455;
inline constexpr double kWagnerA2 = 0.335;
inline constexpr double kWagnerB2 = 0.3;

// Wagner's function (Jones's form) at reduced time s = 2 U t / c (s >= 0).
inline double wagner_function(double s) {
  return 1.0 - kWagnerA1 * std::exp(-kWagnerB1 * s) - kWagnerA2 * std::exp(-kWagnerB2 * s);
}

// Deficiency functions X, Y of the Duhamel integral over reduced time (thesis eqs. 3.20-3.26).
// The input q(s) is taken piecewise linear between steps, for which the recurrence is the exact
// integral of the exponential kernel: unconditionally stable, no stored wake.
// Effective value: q_eff(s) = q(s) - X(s) - Y(s).
struct WagnerState {
  double x = 0.0;
  double y = 0.0;
  double q_last = 0.0;

  // Impulsive start with input q0 at s = 0: q_eff(0) = q0 * phi(0).
  void start(double q0) {
    x = kWagnerA1 * q0;
    y = kWagnerA2 * q0;
    q_last = q0;
  }

  // Advances by reduced-time increment ds >= 0 to input q; returns q_eff. Branch-free, so that
  // SectionArray's element loop vectorises with it inlined.
  double advance(double q, double ds) {
    const double dq = q - q_last;
    const double z1 = kWagnerB1 * ds, z2 = kWagnerB2 * ds;
    const double e1 = detail::exp(-z1), e2 = detail::exp(-z2);
    const double inv_ds = ds > 0.0 ? 1.0 / ds : 0.0;  // one division for both ramp factors
    x = x * e1 + kWagnerA1 * dq * ramp_factor(z1, e1, inv_ds * (1.0 / kWagnerB1));
    y = y * e2 + kWagnerA2 * dq * ramp_factor(z2, e2, inv_ds * (1.0 / kWagnerB2));
    q_last = q;
    return q - x - y;
  }

  double effective() const { return q_last - x - y; }

  // (1 - exp(-z)) / z given e = exp(-z) and inv_z = 1 / z, z = b ds >= 0: its series below
  // z = 1e-3 (where 1 - e would lose digits; the series' truncation error there is below 1e-13).
  static double ramp_factor(double z, double e, double inv_z) {
    const double series = 1.0 - z * (0.5 - z * (1.0 / 6.0 - z / 24.0));
    return z < 1e-3 ? series : (1.0 - e) * inv_z;
  }
};

}  // namespace flapir
