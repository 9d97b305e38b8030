// Sine, cosine and atan2 for the blade-element loop (private to the solver).
//
// The C library's versions cost about 10 ns a sine-cosine pair and 11 ns an atan2 here; the
// loop needs two pairs and one atan2 per element per step (section pitch, rotation of the lift
// vector by the induced angles, geometric angle of attack).
//
// sincos: reduces the
// argument by multiples of pi/2 (Cody-Waite, two-part constant of fdlibm) and evaluates the Taylor
// series to x^15 / x^16 on |r| <= pi/4, where the truncation error is below 5e-17: the result
// is within a few ulp of the correctly rounded value for |x| < 1e5 (checked against std:: in
// tests/fast_math_test.cpp); larger arguments fall back to std::.
#pragma once

#include <cmath>

namespace flapir::detail {

struct SinCos {
  double sin, cos;
};

namespace fast_math {
// 1 / n! for the series, n = 2..18.
inline constexpr double inv_factorial(int n) {
  double f = 1.0;
  for (int k = 2; k <= n; ++k) f *= k;
  return 1.0 / f;
}
// pi/2 = kPio2Hi (its first 33 bits: k * kPio2Hi is exact for |k| < 2^20) + kPio2Lo.
inline constexpr double kPio2Hi = 1.57079632673412561417e+00;
inline constexpr double kPio2Lo = 6.07710050650619224932e-11;
inline constexpr double kTwoOverPi = 6.36619772367581382433e-01;
}  // namespace fast_math

// sin(x) and cos(x).
inline SinCos sincos(double x) {
  using namespace fast_math;
  if (!(std::abs(x) < 1e5)) return {std::sin(x), std::cos(x)};
  const double k = std::nearbyint(x * kTwoOverPi);
  const double r = (x - k * kPio2Hi) - k * kPio2Lo;
  const double r2 = r * r;
  constexpr double s3 = -inv_factorial(3), s5 = inv_factorial(5), s7 = -inv_factorial(7),
                   s9 = inv_factorial(9), s11 = -inv_factorial(11), s13 = inv_factorial(13),
                   s15 = -inv_factorial(15);
  constexpr double c2 = -inv_factorial(2), c4 = inv_factorial(4), c6 = -inv_factorial(6),
                   c8 = inv_factorial(8), c10 = -inv_factorial(10), c12 = inv_factorial(12),
                   c14 = -inv_factorial(14), c16 = inv_factorial(16);
  const double sp =
      s3 + r2 * (s5 + r2 * (s7 + r2 * (s9 + r2 * (s11 + r2 * (s13 + r2 * s15)))));
  const double s = r + r * r2 * sp;
  const double cp =
      c4 + r2 * (c6 + r2 * (c8 + r2 * (c10 + r2 * (c12 + r2 * (c14 + r2 * c16)))));
  const double c = 1.0 + r2 * (c2 + r2 * cp);
  switch (static_cast<long long>(k) & 3) {
    case 0: return {s, c};
    case 1: return {c, -s};
    case 2: return {-s, -c};
    default: return {-c, s};
  }
}

// atan2(y, x) in (-pi, pi]. |y| / |x| (or its inverse) is reduced to t in [0, 1], then to
// v = (t - c) / (1 + t c) with c = k / 8 the nearest eighth, |v| <= 1/16, and
// atan(t) = atan(c) + atan(v) with the series of atan(v) to v^13 (truncation below 1e-18).
// Within about 1 ulp of pi (4.4e-16) of the correctly rounded value (tests/fast_math_test.cpp);
// zeros, infinities and NaN go to std::atan2.
inline double atan2(double y, double x) {
  constexpr double kAtanEighths[9] = {
      0.0,
      0.12435499454676144,
      0.24497866312686414,
      0.35877067027057225,
      0.4636476090008061,
      0.5585993153435624,
      0.6435011087932844,
      0.7188299996216245,
      0.7853981633974483};
  constexpr double kPi = 3.141592653589793, kPio2 = 1.5707963267948966;
  const double ax = std::abs(x), ay = std::abs(y);
  if (!(ax > 0.0 || ay > 0.0) || !(ax < HUGE_VAL) || !(ay < HUGE_VAL)) return std::atan2(y, x);
  const bool swap = ay > ax;
  const double t = swap ? ax / ay : ay / ax;
  const int k = static_cast<int>(t * 8.0 + 0.5);
  const double c = k * 0.125;
  const double v = (t - c) / (1.0 + t * c);
  const double v2 = v * v;
  const double p =
      1.0 + v2 * (-1.0 / 3 + v2 * (1.0 / 5 + v2 * (-1.0 / 7 + v2 * (1.0 / 9 + v2 * (-1.0 / 11 + v2 / 13)))));
  double a = kAtanEighths[k] + v * p;
  if (swap) a = kPio2 - a;
  if (x < 0.0) a = kPi - a;
  return std::copysign(a, y);
}

}  // namespace flapir::detail
