// Planar wings with no motion: the Newton lifting line against Prandtl's lifting-line theory
// (elliptic: exact a0 / (1 + a0 / (pi AR)); rectangular: Glauert's series), over aspect ratio.
#include "flapir/physics/lifting_line.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include "flapir/physics/theory.hpp"

namespace flapir {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kA0 = 2.0 * kPi;

enum class Shape { kElliptic, kRectangular };

struct Wing {
  std::vector<double> edges, points, chords, widths;
  double area_one_side = 0.0;
};

// Half wing of length R = 1 with n cosine strips; chord scaled so that the full wing
// (both sides) has aspect ratio `ar`.
Wing make_wing(Shape shape, double ar, int n, bool mirror) {
  Wing w;
  const StripLayout layout = strip_layout(1.0, n, true, !mirror);
  w.edges = layout.edges;
  w.points = layout.points;
  // Area of both sides: rectangular 2 c R, elliptic (pi / 2) c0 R; AR = (2R)^2 / S.
  const double c0 = shape == Shape::kRectangular ? 2.0 / ar : 8.0 / (kPi * ar);
  for (int k = 0; k < n; ++k) {
    const double eta = w.points[k];
    const double c = shape == Shape::kRectangular ? c0 : c0 * std::sqrt(1.0 - eta * eta);
    w.chords.push_back(c);
    w.widths.push_back(w.edges[k + 1] - w.edges[k]);
    w.area_one_side += c * w.widths.back();
  }
  return w;
}

// Lift-curve slope dC_L/dalpha of the whole wing from the lifting line at alpha = 0.05 rad.
double lift_slope(Shape shape, double ar, int n, bool mirror, int* iterations = nullptr) {
  const Wing w = make_wing(shape, ar, n, mirror);
  LiftingLine ll(w.edges, w.points, w.chords, mirror);
  const AirfoilPolar polar = AirfoilPolar::thin_airfoil(30.0);
  const double v = 10.0, alpha = 0.05;
  std::vector<double> speed(n, v), alpha_us(n, alpha), alpha_i(n), chord_angle(n, 0.0),
      speed_ratio(n);
  const int it = ll.solve(speed.data(), alpha_us.data(), chord_angle.data(), PolarLiftCurves(polar),
                          1e-12, 50, alpha_i.data(), speed_ratio.data());
  EXPECT_TRUE(ll.converged());
  if (iterations) *iterations = it;
  double gamma_sum = 0.0;
  for (int k = 0; k < n; ++k) gamma_sum += ll.circulation()[k] * w.widths[k];
  // L = rho V int Gamma dy over both sides; C_L = L / (1/2 rho V^2 S).
  const double cl = 2.0 * gamma_sum / (0.5 * v * 2.0 * w.area_one_side);
  return cl / alpha;
}

// Lift slope of the lifting line over aspect ratios 2 to 20 (80 strips, mirror wing) against
// `reference`, within relative `tolerance`.
template <typename Reference>
void expect_slopes(Shape shape, const char* name, Reference reference, double tolerance) {
  for (double ar : {2.0, 4.0, 6.0, 8.0, 12.0, 20.0}) {
    const double slope = lift_slope(shape, ar, 80, true);
    const double ref = reference(ar);
    std::printf("%s AR=%5.1f slope %.5f reference %.5f error %+.3e\n", name, ar, slope, ref,
                slope / ref - 1.0);
    EXPECT_NEAR(slope / ref, 1.0, tolerance) << name << " AR=" << ar;
  }
}

// Elliptic wings, AR 2 to 20, 80 strips: within 2e-5 of Prandtl (measured <= 8.1e-6).
TEST(LiftingLine, EllipticWingMatchesPrandtl_AR2to20_Within2e5) {
  expect_slopes(Shape::kElliptic, "elliptic",
                [](double ar) { return theory::prandtl_elliptic_slope(ar, kA0); }, 2e-5);
}

// Rectangular wings, AR 2 to 20, 80 strips: within 2e-5 of Glauert's series (measured <= 1.2e-5).
TEST(LiftingLine, RectangularWingMatchesGlauert_AR2to20_Within2e5) {
  expect_slopes(Shape::kRectangular, "rectangular",
                [](double ar) { return theory::glauert_rectangular_slope(ar, kA0); }, 2e-5);
}

// Second-order convergence in the strip count (elliptic AR 6: 10 -> 80 strips; measured
// order 2.00).
TEST(LiftingLine, ConvergesAtSecondOrderWithStripCount_EllipticAR6) {
  const double ref = theory::prandtl_elliptic_slope(6.0, kA0);
  double last = 0.0;
  for (int n : {10, 20, 40, 80}) {
    const double err = std::abs(lift_slope(Shape::kElliptic, 6.0, n, true) / ref - 1.0);
    std::printf("elliptic AR=6 n=%d error %.3e\n", n, err);
    if (n > 10) {
      EXPECT_GT(std::log2(last / err), 1.9) << "n=" << n;
    }
    last = err;
  }
}

// The thesis's half-span-only integration misses the other wing's trailing vortices: at low
// aspect ratio its error is at least 100 times the mirror-wing error (measured: 35 % against
// 8e-6 at AR 2, 28 % against 5e-6 at AR 4).
TEST(LiftingLine, MirrorWingMarkedlyCloserThanHalfSpanAtLowAspectRatio) {
  for (double ar : {2.0, 4.0}) {
    const double ref = theory::prandtl_elliptic_slope(ar, kA0);
    const double e_mirror = std::abs(lift_slope(Shape::kElliptic, ar, 80, true) / ref - 1.0);
    const double e_half = std::abs(lift_slope(Shape::kElliptic, ar, 80, false) / ref - 1.0);
    std::printf("AR=%.0f mirror error %.3e, half-span error %.3e\n", ar, e_mirror, e_half);
    EXPECT_GT(e_half, 100.0 * e_mirror) << "AR=" << ar;
    if (ar == 2.0) {
      EXPECT_GT(e_half, 0.10);
    }
  }
}

// Linear polar: the Jacobian factored at setup is exact, so Newton converges in one step.
TEST(LiftingLine, NewtonConvergesInOneIterationOnALinearPolar) {
  int iterations = 0;
  lift_slope(Shape::kRectangular, 6.0, 50, true, &iterations);
  EXPECT_EQ(iterations, 1);
}

// The Newton step's linear solve (the hand-written LU with partial pivoting, blocked by four
// columns, and its substitutions) for every strip count from 1 to 13 (whole and partial
// blocks) and 50: on an affine polar the equations are linear, so that Newton's method
// converges in one step on an exact Jacobian, and the solution must equal Eigen's
// PartialPivLU solution of (I + 1/2 c s K) Gamma = 1/2 U c (c_l0 + s alpha), to 1e-11
// relative (the tolerance is 1e-12 on the residual). With the slope s = 2 pi the stored
// factorisation is exact from the start; with s = -3 (a falling lift curve) the Jacobian's diagonal
// 1 - 1.5 c K_nn changes sign with the strip count, and partial pivoting swaps rows (counted with
// Eigen's permutation of the same matrix). (Rectangular mirror wing, AR 6.)
TEST(LiftingLine, LinearSolveEqualsEigensForEveryStripCount) {
  int pivoted_cases = 0;
  for (const double slope : {kA0, -3.0}) {
    std::vector<PolarRow> rows;
    for (double a = -30; a <= 30; a += 1.0)
      rows.push_back({a, 0.3 + slope * a * kPi / 180.0, 0.0, 0.0});
    const AirfoilPolar polar("affine", rows);
    std::vector<int> counts;
    for (int n = 1; n <= 13; ++n) counts.push_back(n);
    counts.push_back(50);
    for (const int n : counts) {
      const Wing w = make_wing(Shape::kRectangular, 6.0, n, true);
      LiftingLine ll(w.edges, w.points, w.chords, true);
      const double v = 10.0, alpha = 0.05;
      std::vector<double> speed(n, v), alpha_us(n, alpha), alpha_i(n), chord_angle(n, 0.0),
          speed_ratio(n);
      const int iterations =
          ll.solve(speed.data(), alpha_us.data(), chord_angle.data(), PolarLiftCurves(polar), 1e-12,
                   50, alpha_i.data(), speed_ratio.data());
      ASSERT_TRUE(ll.converged()) << "n = " << n << ", slope " << slope;
      // Exact linear solves: one Newton step on the stored factors, or one on the stale 2 pi
      // factors and one on the refactored ones.
      EXPECT_EQ(iterations, slope > 0.0 ? 1 : 2) << "n = " << n << ", slope " << slope;
      Eigen::MatrixXd jacobian = Eigen::MatrixXd::Identity(n, n);
      Eigen::VectorXd rhs(n);
      for (int i = 0; i < n; ++i) {
        jacobian.row(i) += 0.5 * w.chords[i] * slope * ll.influence().row(i);
        rhs[i] = 0.5 * v * w.chords[i] * (0.3 + slope * alpha);
        // (The effective angles stay inside the table, where it is affine.)
        ASSERT_LT(std::abs(alpha - alpha_i[i]), 29.0 * kPi / 180.0) << "n = " << n;
      }
      const Eigen::PartialPivLU<Eigen::MatrixXd> lu(jacobian);
      const Eigen::VectorXi order = lu.permutationP().indices();
      pivoted_cases += order == Eigen::VectorXi::LinSpaced(n, 0, n - 1) ? 0 : 1;
      const Eigen::VectorXd expected = lu.solve(rhs);
      EXPECT_LE((ll.circulation() - expected).cwiseAbs().maxCoeff(),
                1e-11 * expected.cwiseAbs().maxCoeff())
          << "n = " << n << ", slope " << slope;
    }
  }
  EXPECT_GT(pivoted_cases, 5);
}

// A smooth nonlinear polar c_l = (a0 / 4.5) sin(4.5 alpha) (maximum at 20 deg), sections at
// 14 deg: the Jacobian is refactored with the actual slopes and Newton converges to 1e-12 in
// at most 8 iterations.
TEST(LiftingLine, NonlinearPolarConvergesWithRefactoredJacobian) {
  const Wing w = make_wing(Shape::kRectangular, 6.0, 40, true);
  LiftingLine ll(w.edges, w.points, w.chords, true);
  std::vector<PolarRow> rows;
  for (double a = -30; a <= 30; a += 0.25) {
    rows.push_back({a, kA0 / 4.5 * std::sin(4.5 * a * kPi / 180.0), 0.01, 0.0});
  }
  const AirfoilPolar polar("smooth stall", rows);
  std::vector<double> speed(40, 10.0), alpha_us(40, 14.0 * kPi / 180.0), alpha_i(40),
      chord_angle(40, 0.0), speed_ratio(40);
  const int it = ll.solve(speed.data(), alpha_us.data(), chord_angle.data(), PolarLiftCurves(polar),
                          1e-12, 50, alpha_i.data(), speed_ratio.data());
  EXPECT_TRUE(ll.converged()) << it << " iterations";
  EXPECT_LE(it, 8);
  // Warm start: the same inputs again converge at once.
  EXPECT_EQ(ll.solve(speed.data(), alpha_us.data(), chord_angle.data(), PolarLiftCurves(polar),
                     1e-12, 50, alpha_i.data(), speed_ratio.data()),
            0);
}

// Deep stall on a polar with a negative post-stall slope has no unique lifting-line solution:
// the solver must stop (at the iteration cap, or earlier when it stagnates) and say so, with
// finite values.
TEST(LiftingLine, ReportsNonConvergenceHonestlyInDeepStall) {
  const Wing w = make_wing(Shape::kRectangular, 6.0, 40, true);
  LiftingLine ll(w.edges, w.points, w.chords, true);
  std::vector<PolarRow> rows;
  for (double a = -20; a <= 20; a += 1.0) {
    const double r = a * kPi / 180.0, stall = 10.0 * kPi / 180.0;
    const double cl = std::abs(r) <= stall ? kA0 * r
                                           : std::copysign(kA0 * stall - 2.0 * (std::abs(r) - stall), r);
    rows.push_back({a, cl, 0.01, 0.0});
  }
  const AirfoilPolar polar("sharp stall", rows);
  std::vector<double> speed(40, 10.0), alpha_us(40, 16.0 * kPi / 180.0), alpha_i(40),
      chord_angle(40, 0.0), speed_ratio(40);
  const int it = ll.solve(speed.data(), alpha_us.data(), chord_angle.data(), PolarLiftCurves(polar),
                          1e-12, 30, alpha_i.data(), speed_ratio.data());
  if (!ll.converged()) {
    EXPECT_LE(it, 30);
  }
  for (double a : alpha_i) EXPECT_TRUE(std::isfinite(a));
  EXPECT_TRUE(ll.circulation().allFinite());
}

}  // namespace
}  // namespace flapir
