// The solver's sine and cosine against the C library's, across the argument range it accepts.
#include "../src/physics/fast_math.hpp"

#include <gtest/gtest.h>

#include <cmath>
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

}  // namespace
}  // namespace flapir
