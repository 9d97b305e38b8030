// The solver's branch-free sine-cosine, atan2 and exp against the C library's, across the
// argument ranges they accept.
#include "flapir/physics/detail/fast_math.hpp"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <random>

namespace flapir {
namespace {

// |error| <= 4e-16 absolute (a few ulp of values <= 1) on 10^6 arguments in [-10, 10] and
// 10^5 in [-1e5, 1e5]; exact quadrant signs at multiples of pi/2.
TEST(FastMath, SinCosMatchesTheCLibrary) {
  std::mt19937_64 rng(11);
  for (double range : {10.0, 1e5}) {
    std::uniform_real_distribution<double> u(-range, range);
    const int n = range < 100 ? 1000000 : 100000;
    double worst = 0.0;
    for (int i = 0; i < n; ++i) {
      const double x = u(rng);
      const detail::SinCos sc = detail::sincos(x);
      worst = std::max({worst, std::abs(sc.sin - std::sin(x)), std::abs(sc.cos - std::cos(x))});
    }
    EXPECT_LT(worst, 4e-16) << "range " << range;
  }
  EXPECT_EQ(detail::sincos(0.0).sin, 0.0);
  EXPECT_EQ(detail::sincos(0.0).cos, 1.0);
  EXPECT_NEAR(detail::sincos(M_PI).cos, -1.0, 1e-16);
  EXPECT_EQ(detail::sincos(1e300).sin, std::sin(1e300));  // fallback
  EXPECT_TRUE(std::isnan(detail::sincos(std::nan("")).sin));
}

// |error| <= 1e-15 absolute on 10^6 random (y, x) over all quadrants and magnitudes 1e-3..1e3,
// and on ratios near the 0.66 switch of the reduction; exact special cases.
TEST(FastMath, Atan2MatchesTheCLibrary) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0), e(-3.0, 3.0);
  double worst = 0.0;
  for (int i = 0; i < 1000000; ++i) {
    const double y = u(rng) * std::pow(10.0, e(rng)), x = u(rng) * std::pow(10.0, e(rng));
    worst = std::max(worst, std::abs(detail::atan2(y, x) - std::atan2(y, x)));
  }
  for (int i = 0; i < 100000; ++i) {
    const double x = 1.0 + u(rng), y = x * (0.66 + 1e-3 * u(rng));
    worst = std::max(worst, std::abs(detail::atan2(y, x) - std::atan2(y, x)));
  }
  EXPECT_LT(worst, 1e-15);
  for (double y : {0.0, -0.0, 1.0, -1.0}) {
    for (double x : {0.0, -0.0, 1.0, -1.0}) {
      EXPECT_EQ(detail::atan2(y, x), std::atan2(y, x)) << y << " " << x;
    }
  }
  EXPECT_EQ(detail::atan2(1.0, 1.0), std::atan2(1.0, 1.0));
  EXPECT_TRUE(std::isnan(detail::atan2(std::nan(""), 1.0)));
}

// Relative error <= 2.5e-16 (about 1 ulp) on 10^6 arguments in [-700, 700] and 10^5 in
// [-1e-3, 1e-3]; exp(0) = 1; below ln(2^-1022) 0, above 709 +inf, NaN stays NaN.
TEST(FastMath, ExpMatchesTheCLibrary) {
  std::mt19937_64 rng(3);
  for (double range : {700.0, 1e-3}) {
    std::uniform_real_distribution<double> u(-range, range);
    const int n = range > 1 ? 1000000 : 100000;
    double worst = 0.0;
    for (int i = 0; i < n; ++i) {
      const double x = u(rng), exact = std::exp(x);
      worst = std::max(worst, std::abs(detail::exp(x) - exact) / exact);
    }
    EXPECT_LT(worst, 2.5e-16) << "range " << range;
  }
  EXPECT_EQ(detail::exp(0.0), 1.0);
  EXPECT_EQ(detail::exp(-709.0), 0.0);
  EXPECT_GT(detail::exp(-708.0), 0.0);
  EXPECT_NEAR(detail::exp(709.0) / std::exp(709.0), 1.0, 1e-15);
  EXPECT_EQ(detail::exp(710.0), HUGE_VAL);
  EXPECT_TRUE(std::isnan(detail::exp(std::nan(""))));
}

// Exact quadrant signs and values at multiples of pi/2 and across quadrant boundaries: the
// bit-select of sine and cosine by quadrant.
TEST(FastMath, SinCosQuadrantsSelectAndSignCorrectly) {
  for (int q = -8; q <= 8; ++q) {
    for (double offset : {-0.3, 0.0, 0.3}) {
      const double x = q * M_PI_2 + offset;
      const detail::SinCos sc = detail::sincos(x);
      EXPECT_NEAR(sc.sin, std::sin(x), 4e-16) << x;
      EXPECT_NEAR(sc.cos, std::cos(x), 4e-16) << x;
      EXPECT_EQ(std::signbit(sc.sin), std::signbit(std::sin(x))) << x;
    }
  }
}

// select(c, a, b) is c ? a : b to the bit, for signed zeros, infinities and NaN too.
TEST(FastMath, SelectPicksTheOperandBitForBit) {
  const double values[] = {0.0, -0.0, 1.5, -HUGE_VAL, std::nan("")};
  for (double a : values) {
    for (double b : values) {
      EXPECT_EQ(std::bit_cast<std::uint64_t>(detail::select(true, a, b)),
                std::bit_cast<std::uint64_t>(a));
      EXPECT_EQ(std::bit_cast<std::uint64_t>(detail::select(false, a, b)),
                std::bit_cast<std::uint64_t>(b));
    }
  }
}

}  // namespace
}  // namespace flapir
