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

// Wagner's function as a sum of exponentials, phi(s) = 1 - sum_i A_i exp(-b_i s), with
// sum_i A_i = 1/2 (phi(0) = 1/2, the exact value); unused terms have A = b = 0.
inline constexpr int kMaxWagnerTerms = 4;
struct WagnerFunction {
  // The first `n` of `amplitudes` and `rates` (> 0); the rest must be 0.
  constexpr WagnerFunction(int n, const double (&amplitudes)[kMaxWagnerTerms],
                           const double (&rates)[kMaxWagnerTerms])
      : terms(n) {
    for (int i = 0; i < kMaxWagnerTerms; ++i) {
      A[i] = amplitudes[i];
      b[i] = rates[i];
      inv_b[i] = rates[i] > 0.0 ? 1.0 / rates[i] : 0.0;
    }
  }
  int terms = 0;
  double A[kMaxWagnerTerms] = {};
  double b[kMaxWagnerTerms] = {};
  double inv_b[kMaxWagnerTerms] = {};  // 1 / b (0 for unused terms), for the recurrence
  // phi(s) at reduced time s = 2 U t / c >= 0.
  double operator()(double s) const {
    double phi = 1.0;
    for (int i = 0; i < terms; ++i) phi -= A[i] * std::exp(-b[i] * s);
    return phi;
  }
};

// R. T. Jones's two terms [1], the thesis's choice (eq. 3.19): up to 0.0107 below the exact
// function (1.07 % at s = 1).
inline constexpr WagnerFunction kJonesWagner{2, {0.165, 0.335, 0.0, 0.0}, {0.0455, 0.3, 0.0, 0.0}};

// Four terms fitted to the exact function (theory::WagnerExact) for the least largest
// deviation over s in [0, 10^4] (1,200 points spaced evenly in log s), sum A = 1/2 imposed:
// within 6.6e-4 of it for all s (tests/wagner_test.cpp). The slowest term (b = 0.0034) follows
// the exact function's slow approach to 1 (1 - phi ~ 1/s): an impulsive start's effect decays
// over hundreds of semichords, as it does in the exact theory.
inline constexpr WagnerFunction kAccurateWagner{
    4,
    {0.01134849, 0.0860518, 0.2747534, 0.5 - 0.01134849 - 0.0860518 - 0.2747534},
    {0.00342289, 0.03639612, 0.16251351, 0.57607122}};

// Deficiency functions of the Duhamel integral over reduced time (thesis eqs. 3.20-3.26), one
// per term of a WagnerFunction. The input q(s) is taken piecewise linear between steps, for
// which the recurrence is the exact integral of the exponential kernel: unconditionally
// stable, no stored wake. Effective value: q_eff(s) = q(s) - sum_i X_i(s).
struct WagnerState {
  double x[kMaxWagnerTerms] = {};
  double q_last = 0.0;

  // Impulsive start with input q0 at s = 0: q_eff(0) = q0 * phi(0).
  void start(const WagnerFunction& w, double q0) {
    for (int i = 0; i < kMaxWagnerTerms; ++i) x[i] = w.A[i] * q0;
    q_last = q0;
  }

  // Advances by reduced-time increment ds >= 0 to input q; returns q_eff. Branch-free over a
  // fixed number of terms (unused terms have A = 0), so that SectionArray's element loop
  // vectorises with it inlined.
  double advance(const WagnerFunction& w, double q, double ds) {
    const double dq = q - q_last;
    const double inv_ds = ds > 0.0 ? 1.0 / ds : 0.0;  // one division for every ramp factor
    double q_eff = q;
    for (int i = 0; i < kMaxWagnerTerms; ++i) {
      const double z = w.b[i] * ds, e = detail::exp(-z);
      x[i] = x[i] * e + w.A[i] * dq * ramp_factor(z, e, inv_ds * w.inv_b[i]);
      q_eff -= x[i];
    }
    q_last = q;
    return q_eff;
  }

  // A step of ds prepared before its input q is known (the lifting line's downwash, solved
  // for): advance(w, q, ds) = gain * q + offset, and commit(q) applies the step with the
  // per-term decay and ramp computed here, so their exponentials are taken once.
  struct Response {
    double gain = 1.0, offset = 0.0;
    double decay[kMaxWagnerTerms] = {}, ramp[kMaxWagnerTerms] = {};
  };
  Response response(const WagnerFunction& w, double ds) const {
    // (Built at its return, not filled in after a default construction: GCC does not
    // vectorise a loop over strips whose body zero-fills a Response first.)
    const double inv_ds = ds > 0.0 ? 1.0 / ds : 0.0;
    double decay[kMaxWagnerTerms], ramp[kMaxWagnerTerms], gain = 1.0, offset = 0.0;
    for (int i = 0; i < kMaxWagnerTerms; ++i) {
      const double z = w.b[i] * ds;
      decay[i] = detail::exp(-z);
      ramp[i] = w.A[i] * ramp_factor(z, decay[i], inv_ds * w.inv_b[i]);
      gain -= ramp[i];
      offset -= x[i] * decay[i] - ramp[i] * q_last;
    }
    static_assert(kMaxWagnerTerms == 4);
    return {gain, offset, {decay[0], decay[1], decay[2], decay[3]}, {ramp[0], ramp[1], ramp[2], ramp[3]}};
  }
  // The step prepared by response(), to input q.
  void commit(const Response& r, double q) {
    for (int i = 0; i < kMaxWagnerTerms; ++i) x[i] = x[i] * r.decay[i] + r.ramp[i] * (q - q_last);
    q_last = q;
  }

  double effective() const {
    double q_eff = q_last;
    for (int i = 0; i < kMaxWagnerTerms; ++i) q_eff -= x[i];
    return q_eff;
  }

  // (1 - exp(-z)) / z given e = exp(-z) and inv_z = 1 / z, z = b ds >= 0: its series below
  // z = 1e-3 (where 1 - e would lose digits; the series' truncation error there is below 1e-13).
  static double ramp_factor(double z, double e, double inv_z) {
    const double series = 1.0 - z * (0.5 - z * (1.0 / 6.0 - z / 24.0));
    return z < 1e-3 ? series : (1.0 - e) * inv_z;
  }
};

}  // namespace flapir
