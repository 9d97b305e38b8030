// The extremes of a periodic history between its samples (cycle_extremes.hpp).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include "flapir/physics/cycle_extremes.hpp"

namespace flapir {
namespace {

// A two-harmonic periodic signal of period 1 with an asymmetric peak.
double signal(double t, double phase) {
  const double w = 2.0 * std::numbers::pi;
  return 0.2 + 1.3 * std::cos(w * t + phase) + 0.4 * std::cos(2.0 * w * t + 0.7 + 2.0 * phase);
}

std::vector<double> samples(int n, double phase, int periods = 1) {
  std::vector<double> y(static_cast<std::size_t>(n * periods));
  for (std::size_t k = 0; k < y.size(); ++k) y[k] = signal(static_cast<double>(k) / n, phase);
  return y;
}

// The signal's extremes on a grid of 200,000 points per period (error below 1e-9).
Extremes exact(double phase) {
  Extremes e{std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};
  for (int k = 0; k < 200000; ++k) {
    const double y = signal(k / 200000.0, phase);
    e.min = std::min(e.min, y);
    e.max = std::max(e.max, y);
  }
  return e;
}

// At 80 samples per period, for every placement of the samples on the signal (41 phases
// across one step), the interpolated extremes are within 2e-5 of the signal's (measured: 9.7e-6,
// of a range of 2.86); the largest and smallest samples miss them by up to 2.1e-3.
TEST(CycleExtremes, InterpolatedExtremesAreCloseToTheSignalsForAnySamplePlacement) {
  const int n = 80;
  double worst = 0.0, worst_sample = 0.0;
  for (int j = 0; j <= 40; ++j) {
    const double phase = 2.0 * std::numbers::pi / n * j / 40.0;
    const std::vector<double> y = samples(n, phase);
    const Extremes e = periodic_extremes(y.data(), y.size());
    const Extremes ref = exact(phase);
    worst = std::max({worst, std::abs(e.max - ref.max), std::abs(e.min - ref.min)});
    const auto [lo, hi] = std::minmax_element(y.begin(), y.end());
    worst_sample = std::max({worst_sample, ref.max - *hi, *lo - ref.min});
    EXPECT_GE(e.max, *hi);
    EXPECT_LE(e.min, *lo);
  }
  EXPECT_LT(worst, 2e-5);
  EXPECT_GT(worst_sample, 1e-3);  // what the interpolation is for
}

// Third order in the step at least: the worst error over the sample placements falls about
// 10-fold from 80 to 160 samples per period (third order: 8-fold).
TEST(CycleExtremes, ErrorFallsWithTheCubeOfTheStepAtLeast) {
  double worst[2] = {0.0, 0.0};
  for (int level = 0; level < 2; ++level) {
    const int n = 80 << level;
    for (int j = 0; j <= 20; ++j) {
      const double phase = 2.0 * std::numbers::pi / n * j / 20.0;
      const std::vector<double> y = samples(n, phase);
      worst[level] =
          std::max(worst[level], std::abs(periodic_extremes(y.data(), y.size()).max - exact(phase).max));
    }
  }
  EXPECT_GT(worst[0] / worst[1], 8.0);
}

// Several periods give what one does.
TEST(CycleExtremes, SeveralPeriodsGiveOnePeriodsExtremes) {
  const std::vector<double> one = samples(80, 0.1), three = samples(80, 0.1, 3);
  const Extremes a = periodic_extremes(one.data(), one.size());
  const Extremes b = periodic_extremes(three.data(), three.size());
  EXPECT_NEAR(a.max, b.max, 1e-14);
  EXPECT_NEAR(a.min, b.min, 1e-14);
}

// Samples monotone on both sides of their extreme with straight flanks (a tent): the
// interpolant does not overshoot, and the extremes are the samples'.
TEST(CycleExtremes, TentKeepsItsSampleExtremes) {
  std::vector<double> y;
  for (int k = 0; k < 20; ++k) y.push_back(k < 10 ? k : 20 - k);
  const Extremes e = periodic_extremes(y.data(), y.size());
  EXPECT_DOUBLE_EQ(e.max, 10.0);
  EXPECT_DOUBLE_EQ(e.min, 0.0);
}

TEST(CycleExtremes, ShortAndDegenerateInputs) {
  EXPECT_EQ(periodic_extremes(nullptr, 0).max, 0.0);
  const double two[] = {1.0, -2.0};
  EXPECT_EQ(periodic_extremes(two, 2).max, 1.0);
  EXPECT_EQ(periodic_extremes(two, 2).min, -2.0);
  const double flat[] = {3.0, 3.0, 3.0, 3.0};
  EXPECT_EQ(periodic_extremes(flat, 4).max, 3.0);
  EXPECT_EQ(periodic_extremes(flat, 4).min, 3.0);
  const double bad[] = {1.0, std::nan(""), 2.0, 0.0};
  EXPECT_TRUE(std::isnan(periodic_extremes(bad, 4).max));
  EXPECT_TRUE(std::isnan(periodic_extremes(bad, 4).min));
}

}  // namespace
}  // namespace flapir
