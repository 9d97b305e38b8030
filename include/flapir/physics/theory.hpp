// Analytical references the solver is judged against: Wagner, Theodorsen, Prandtl, Garrick.
//
// References
//  [1] T. Theodorsen, NACA Report 496, 1935; BAH (Aeroelasticity, 1955) eqs. 5-311, 5-312.
//  [2] R. T. Jones, NACA Report 667, 1940 (exponential approximation of Wagner's function).
//  [3] L. Prandtl / H. Glauert, The Elements of Aerofoil and Airscrew Theory, 1926, ch. XI.
//  [4] I. E. Garrick, "Propulsion of a flapping and oscillating airfoil", NACA Report 567, 1936.
#pragma once

#include <complex>
#include <vector>

#include "flapir/physics/wagner.hpp"

namespace flapir::theory {

// Theodorsen's function C(k) = H1(k) / (H1(k) + i H0(k)), H = Hankel functions of the second
// kind, at reduced frequency k = omega b / U > 0 [1].
std::complex<double> theodorsen_exact(double k);

// Wagner's indicial lift function, exact: phi(s) = 1/2 + (2/pi) int_0^inf (F(k) - 1/2)/k
// sin(k s) dk, F = Re C(k) of theodorsen_exact (BAH §5-6; model.md §2). Evaluated as
// 1/2 + (2/pi) [arctan(s) / 2 + int_0^60 h(k) sin(k s) dk] with h(k) = (F(k) - 1/2 -
// e^{-k}/2) / k, bounded at k = 0 (the e^{-k} term, integrated in closed form, takes out
// F(0) - 1/2 = 1/2), h tabulated once on 20,000 intervals clustered at k = 0, linear on each and
// integrated against sin(k s) exactly (Filon), so that any s >= 0 costs the same; beyond k = 60
// |h| < 1e-7. Matches model.md's checkpoints (tests/wagner_test.cpp); about 1 ms per value.
class WagnerExact {
 public:
  // Tabulates h (20,001 evaluations of theodorsen_exact).
  WagnerExact();
  // phi(s) at reduced time s >= 0.
  double operator()(double s) const;

 private:
  std::vector<double> k_, h_;
};

// The transfer function of an exponential Wagner function (Jones's [2], or FlapIR's fit):
// C(k) = 1 - sum_i A_i ik / (ik + b_i). This is what the indicial method with that function
// reproduces exactly as dt -> 0.
std::complex<double> theodorsen_of(const WagnerFunction& wagner, double k);

// Complex amplitudes of lift (N/m, positive up) and moment about the pitch axis (N m/m,
// nose-up) for h = h0 e^{i omega t} (plunge, positive down, m) and alpha = alpha0 e^{i omega t}
// (rad), with density rho, speed U, semichord b, pitch-axis parameter a, and the
// circulation function value C [1, eqs. 5-311, 5-312].
struct HarmonicLoads {
  std::complex<double> lift;
  std::complex<double> moment;
};
HarmonicLoads theodorsen_loads(double rho, double u, double b, double a, double omega,
                               std::complex<double> h0, std::complex<double> alpha0,
                               std::complex<double> c_of_k);

// Lift-curve slope dC_L/dalpha (1/rad) of an elliptic wing of aspect ratio AR with section
// slope a0: a0 / (1 + a0 / (pi AR)) [3].
double prandtl_elliptic_slope(double aspect_ratio, double a0);

// Lift-curve slope of an untwisted rectangular wing by Glauert's series with `terms` odd
// terms collocated on (0, pi/2] [3]. Converged to 1e-6 relative with 200 terms.
double glauert_rectangular_slope(double aspect_ratio, double a0, int terms = 200);

// Garrick's mean thrust coefficient T / (1/2 rho U^2 c) of a plate plunging with amplitude h0
// at reduced frequency k, from leading-edge suction: C_T = pi k^2 (h0/b)^2 |C(k)|^2 [4].
double garrick_plunge_thrust(double k, double h0_over_b, std::complex<double> c_of_k);

}  // namespace flapir::theory
