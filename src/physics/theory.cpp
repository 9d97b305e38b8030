// Analytical references (see theory.hpp for sources).
#include "flapir/physics/theory.hpp"

#include <Eigen/Dense>
#include <cmath>
#include <numbers>

#include "flapir/physics/wagner.hpp"

namespace flapir::theory {

using cd = std::complex<double>;
constexpr cd kI{0.0, 1.0};

std::complex<double> theodorsen_exact(double k) {
  const cd h1(std::cyl_bessel_j(1.0, k), -std::cyl_neumann(1.0, k));
  const cd h0(std::cyl_bessel_j(0.0, k), -std::cyl_neumann(0.0, k));
  return h1 / (h1 + kI * h0);
}

WagnerExact::WagnerExact() {
  constexpr int kIntervals = 20000;
  constexpr double kMax = 60.0;
  for (int j = 0; j <= kIntervals; ++j) {
    const double u = static_cast<double>(j) / kIntervals;
    const double k = kMax * u * u * u;  // clustered at 0, where F(k) varies like k ln k
    // h at k -> 0 is its limit, continued from the first node.
    const double kk = j == 0 ? kMax * 1e-15 : k;
    k_.push_back(k);
    h_.push_back((theodorsen_exact(kk).real() - 0.5 - 0.5 * std::exp(-kk)) / kk);
  }
  h_[0] = h_[1];
}

double WagnerExact::operator()(double s) const {
  double integral = 0.0;
  for (std::size_t j = 0; j + 1 < k_.size(); ++j) {
    const double k0 = k_[j], k1 = k_[j + 1], h0 = h_[j], h1 = h_[j + 1];
    const double dk = k1 - k0;
    if (s * dk < 1e-2) {  // no oscillation within the interval: trapezoid
      integral += 0.5 * dk * (h0 * std::sin(k0 * s) + h1 * std::sin(k1 * s));
      continue;
    }
    // int_k0^k1 (h0 + m (k - k0)) sin(k s) dk, m = (h1 - h0) / dk.
    const double m = (h1 - h0) / dk;
    const double c0 = std::cos(k0 * s), c1 = std::cos(k1 * s);
    const double s0 = std::sin(k0 * s), s1 = std::sin(k1 * s);
    integral += (h0 * c0 - h1 * c1) / s + m * (s1 - s0) / (s * s);
  }
  return 0.5 + (2.0 / std::numbers::pi) * (0.5 * std::atan(s) + integral);
}

std::complex<double> theodorsen_of(const WagnerFunction& wagner, double k) {
  const cd ik = kI * k;
  cd c = 1.0;
  for (int i = 0; i < wagner.terms; ++i) c -= wagner.A[i] * ik / (ik + wagner.b[i]);
  return c;
}

HarmonicLoads theodorsen_loads(double rho, double u, double b, double a, double omega, cd h0,
                               cd alpha0, cd c_of_k) {
  const double pi = std::numbers::pi;
  const cd hdot = kI * omega * h0, hddot = -omega * omega * h0;
  const cd adot = kI * omega * alpha0, addot = -omega * omega * alpha0;
  const cd w34 = hdot + u * alpha0 + b * (0.5 - a) * adot;  // three-quarter-chord downwash
  HarmonicLoads out;
  out.lift = pi * rho * b * b * (hddot + u * adot - b * a * addot) + 2.0 * pi * rho * u * b * c_of_k * w34;
  out.moment = pi * rho * b * b *
                   (b * a * hddot - u * b * (0.5 - a) * adot - b * b * (0.125 + a * a) * addot) +
               2.0 * pi * rho * u * b * b * (a + 0.5) * c_of_k * w34;
  return out;
}

double prandtl_elliptic_slope(double aspect_ratio, double a0) {
  return a0 / (1.0 + a0 / (std::numbers::pi * aspect_ratio));
}

double glauert_rectangular_slope(double aspect_ratio, double a0, int terms) {
  // Gamma = 2 b V sum A_n sin(n theta), n odd; sum A_n sin(n th)(n mu + sin th) = mu sin th,
  // mu = a0 c / (4 b) = a0 / (4 AR) for a rectangular wing (alpha = 1).
  const double mu = a0 / (4.0 * aspect_ratio);
  Eigen::MatrixXd m(terms, terms);
  Eigen::VectorXd rhs(terms);
  for (int i = 0; i < terms; ++i) {
    const double th = 0.5 * std::numbers::pi * (i + 1) / terms;
    for (int j = 0; j < terms; ++j) {
      const int n = 2 * j + 1;
      m(i, j) = std::sin(n * th) * (n * mu + std::sin(th));
    }
    rhs(i) = mu * std::sin(th);
  }
  const Eigen::VectorXd a = m.partialPivLu().solve(rhs);
  return std::numbers::pi * aspect_ratio * a(0);
}

double garrick_plunge_thrust(double k, double h0_over_b, cd c_of_k) {
  return std::numbers::pi * k * k * h0_over_b * h0_over_b * std::norm(c_of_k);
}

}  // namespace flapir::theory
