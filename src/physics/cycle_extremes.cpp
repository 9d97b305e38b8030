#include "flapir/physics/cycle_extremes.hpp"

#include <cmath>
#include <initializer_list>

namespace flapir {
namespace {

// The largest value of sign * h on [0, 1], h the cubic Hermite polynomial from p0 to p1 with
// end slopes m0, m1 (per interval), at its end points or where its derivative vanishes.
double largest_on_interval(double p0, double p1, double m0, double m1, double sign) {
  // h(s) = p0 + m0 s + b s^2 + c s^3.
  const double b = 3.0 * (p1 - p0) - 2.0 * m0 - m1, c = 2.0 * (p0 - p1) + m0 + m1;
  double best = sign * p0 > sign * p1 ? sign * p0 : sign * p1;
  // h'(s) = 3c s^2 + 2b s + m0 = 0, by the cancellation-free form of the quadratic formula.
  const double qa = 3.0 * c, qb = 2.0 * b, qc = m0;
  const double disc = qb * qb - 4.0 * qa * qc;
  if (!(disc >= 0.0)) return best;
  const double q = -0.5 * (qb + std::copysign(std::sqrt(disc), qb));
  for (const double s : {qa != 0.0 ? q / qa : -1.0, q != 0.0 ? qc / q : -1.0}) {
    if (s > 0.0 && s < 1.0) {
      const double h = sign * (p0 + s * (m0 + s * (b + s * c)));
      if (h > best) best = h;
    }
  }
  return best;
}

}  // namespace

Extremes periodic_extremes(const double* y, std::size_t n) {
  if (n == 0) return {};
  Extremes e{y[0], y[0]};
  for (std::size_t k = 0; k < n; ++k) {
    if (std::isnan(y[k])) return {std::nan(""), std::nan("")};
    if (y[k] < e.min) e.min = y[k];
    if (y[k] > e.max) e.max = y[k];
  }
  if (n < 3) return e;
  for (std::size_t k = 0; k < n; ++k) {
    const double before = y[(k + n - 1) % n], p0 = y[k], p1 = y[(k + 1) % n],
                 after = y[(k + 2) % n];
    const double m0 = 0.5 * (p1 - before), m1 = 0.5 * (after - p0);
    const double high = largest_on_interval(p0, p1, m0, m1, 1.0);
    const double low = -largest_on_interval(p0, p1, m0, m1, -1.0);
    if (high > e.max) e.max = high;
    if (low < e.min) e.min = low;
  }
  return e;
}

}  // namespace flapir
