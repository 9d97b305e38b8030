// Nonlinear numerical lifting line, Newton solution (model.md §3).
#include "flapir/physics/lifting_line.hpp"

#include <algorithm>
#include <limits>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "flapir/physics/unsteady_section.hpp"
#include "vector_dispatch.hpp"

namespace flapir {

namespace {
// Refactor the Jacobian when a step reduces the residual by less than this factor: an exact
// Jacobian gives quadratic convergence, a stale one linear convergence at about this rate.
constexpr double kSlowConvergence = 0.05;
constexpr int kMaxHalvings = 8;
// The factorisation's columns are padded to a multiple of this many rows (an AVX2 vector), and
// its loops are blocked by as many columns (written out for four).
constexpr int kVectorRows = 4;
static_assert(kVectorRows == 4);
// A solve that has not reduced its smallest residual by kProgress within kStagnation
// iterations stops (not converged).
constexpr double kProgress = 0.99;
constexpr int kStagnation = 6;

// The triangle of L's four columns k0..k0+3 (column-major, leading dimension ld) applied to
// x's rows k0..k0+3 as a column-by-column forward substitution does: rows k0+1..k0+3 by the
// block's triangle; y receives the four rows after it.
FLAPIR_ALWAYS_INLINE void apply_block_triangle(const double* l, int ld, int k0, double* x,
                                               double* y) {
  const double* c0 = l + k0 * ld;
  const double* c1 = c0 + ld;
  const double* c2 = c1 + ld;
  y[0] = x[k0];
  x[k0 + 1] -= c0[k0 + 1] * y[0];
  x[k0 + 2] -= c0[k0 + 2] * y[0];
  x[k0 + 3] -= c0[k0 + 3] * y[0];
  y[1] = x[k0 + 1];
  x[k0 + 2] -= c1[k0 + 2] * y[1];
  x[k0 + 3] -= c1[k0 + 3] * y[1];
  y[2] = x[k0 + 2];
  x[k0 + 3] -= c2[k0 + 3] * y[2];
  y[3] = x[k0 + 3];
}

// The four columns k0..k0+3 of a unit lower triangular L (column-major, leading dimension ld,
// rows padded to ld) applied to x as in a column-by-column forward substitution: x's rows
// k0+1..k0+3 by the block's triangle, then every row from k0+4 to ld by the block's four
// columns in one pass, each element its updates in column order (the column-by-column result
// to the last bit). factor() applies it to each later column of a panel, solve_step() to the
// right-hand side.
FLAPIR_ALWAYS_INLINE void apply_lower_block(const double* l, int ld, int k0, double* x) {
  const double* __restrict c0 = l + k0 * ld;
  const double* __restrict c1 = c0 + ld;
  const double* __restrict c2 = c1 + ld;
  const double* __restrict c3 = c2 + ld;
  double y[4];
  apply_block_triangle(l, ld, k0, x, y);
  double* __restrict rows = x;
#pragma omp simd
  for (int i = k0 + kVectorRows; i < ld; ++i) {
    double r = rows[i];
    r -= c0[i] * y[0];
    r -= c1[i] * y[1];
    r -= c2[i] * y[2];
    r -= c3[i] * y[3];
    rows[i] = r;
  }
}

// apply_lower_block on two vectors x and z in one pass, each loaded element of L serving both
// (each result the same as apply_lower_block's on it alone): factor()'s later columns by pairs.
FLAPIR_ALWAYS_INLINE void apply_lower_block_to_two(const double* l, int ld, int k0, double* x,
                                                   double* z) {
  const double* __restrict c0 = l + k0 * ld;
  const double* __restrict c1 = c0 + ld;
  const double* __restrict c2 = c1 + ld;
  const double* __restrict c3 = c2 + ld;
  double y[4], v[4];
  apply_block_triangle(l, ld, k0, x, y);
  apply_block_triangle(l, ld, k0, z, v);
  double* __restrict xs = x;
  double* __restrict zs = z;
#pragma omp simd
  for (int i = k0 + kVectorRows; i < ld; ++i) {
    double r = xs[i], q = zs[i];
    r -= c0[i] * y[0];
    q -= c0[i] * v[0];
    r -= c1[i] * y[1];
    q -= c1[i] * v[1];
    r -= c2[i] * y[2];
    q -= c2[i] * v[2];
    r -= c3[i] * y[3];
    q -= c3[i] * v[3];
    xs[i] = r;
    zs[i] = q;
  }
}

// Rows i0..i0+kRows-1 of y = K x (+ h when h is not null), K an n x n column-major matrix:
// the block's sums held in registers across the columns (one load of K per multiply-add),
// each row's sum formed in column order from 0.
template <int kRows>
FLAPIR_ALWAYS_INLINE void multiply_row_block(int n, const double* k, const double* x,
                                             const double* h, int i0, double* y) {
  double sum[kRows] = {};
  for (int j = 0; j < n; ++j) {
    const double xj = x[j];
    const double* __restrict column = k + j * n + i0;
#pragma omp simd
    for (int r = 0; r < kRows; ++r) sum[r] += column[r] * xj;
  }
  for (int r = 0; r < kRows; ++r) y[i0 + r] = h ? sum[r] + h[i0 + r] : sum[r];
}

// y = K x (+ h when h is not null) inside a run_vectorised body, by blocks of 16 rows, then
// of kVectorRows, then single rows.
FLAPIR_ALWAYS_INLINE void multiply_kernel(int n, const double* k, const double* x, const double* h,
                                          double* y) {
  constexpr int kBlockRows = 16;
  int i0 = 0;
  for (; i0 + kBlockRows <= n; i0 += kBlockRows) multiply_row_block<kBlockRows>(n, k, x, h, i0, y);
  for (; i0 + kVectorRows <= n; i0 += kVectorRows)
    multiply_row_block<kVectorRows>(n, k, x, h, i0, y);
  for (; i0 < n; ++i0) multiply_row_block<1>(n, k, x, h, i0, y);
}
}  // namespace

void PolarLiftCurves::lift_all(std::size_t n, const double* alpha_eff, double* cl,
                               double* slope) const {
  detail::run_vectorised([&]() FLAPIR_INLINE_BODY {
    const PolarTable polar = polar_.table();
#pragma omp simd
    for (std::size_t i = 0; i < n; ++i) {
      const PolarPoint pp = polar.lookup(alpha_eff[i]);
      cl[i] = pp.cl;
      slope[i] = pp.cl_slope;
    }
  });
}

StripLayout strip_layout(double length, int n, bool cosine, bool both_ends) {
  StripLayout out;
  auto at = [&](double u) {  // u in [0, 1] along the strips
    if (!cosine) return length * u;
    if (both_ends) return 0.5 * length * (1.0 - std::cos(std::numbers::pi * u));
    return length * std::sin(0.5 * std::numbers::pi * u);
  };
  for (int k = 0; k <= n; ++k) out.edges.push_back(at(static_cast<double>(k) / n));
  for (int k = 0; k < n; ++k) out.points.push_back(at((k + 0.5) / n));
  return out;
}

LiftingLine::LiftingLine(const std::vector<double>& edges, const std::vector<double>& points,
                         const std::vector<double>& chords, bool mirror,
                         const std::vector<double>& wake_speed, const WagnerFunction& wagner)
    : unsteady_(!wake_speed.empty()), wagner_(wagner) {
  const auto n = static_cast<Eigen::Index>(chords.size());
  if (n < 1 || edges.size() != chords.size() + 1 || points.size() != chords.size())
    throw std::invalid_argument("lifting line: need n chords, n points and n+1 strip edges");
  k_.resize(n, n);
  const double inv4pi = 1.0 / (4.0 * std::numbers::pi);
  for (Eigen::Index i = 0; i < n; ++i) {
    const double eta = points[i];
    for (Eigen::Index m = 0; m < n; ++m) {
      // Strip m: +Gamma_m leaves its left edge, -Gamma_m its right edge (dGamma = right - left).
      double w = 1.0 / (eta - edges[m]) - 1.0 / (eta - edges[m + 1]);
      if (mirror) {  // image strip on [-edges[m+1], -edges[m]]
        w += 1.0 / (eta + edges[m + 1]) - 1.0 / (eta + edges[m]);
      }
      k_(i, m) = w * inv4pi;
    }
  }
  chord_ = Eigen::Map<const Eigen::VectorXd>(chords.data(), n);
  gamma_ = Eigen::VectorXd::Zero(n);
  residual_.resize(n);
  previous_.resize(n);
  last_solution_.resize(n);
  solution_before_.resize(n);
  best_.resize(n);
  trial_alpha_.resize(n);
  trial_cl_.resize(n);
  step_.resize(n);
  downwash_.resize(n);
  slope_.resize(n);
  half_chord_slope_.resize(n);
  inflow_.resize(n);
  sin_inflow_.resize(n);
  cos_inflow_.resize(n);
  sin_effective_.resize(n);
  cos_effective_.resize(n);
  upper_.resize((n + kVectorRows - 1) / kVectorRows * kVectorRows, n);
  lower_ = Eigen::MatrixXd::Zero(upper_.rows(), n);
  solve_work_.resize(upper_.rows());
  inverse_diagonal_.resize(n);
  pivots_.assign(static_cast<std::size_t>(n), 0);
  for (int k = 0; k < kMaxWagnerTerms; ++k) {
    lag_x_[k].assign(static_cast<std::size_t>(n), 0.0);
    lag_decay_[k].assign(static_cast<std::size_t>(n), 0.0);
    lag_ramp_[k].assign(static_cast<std::size_t>(n), 0.0);
  }
  lag_q_.assign(static_cast<std::size_t>(n), 0.0);
  start_steps_.assign(static_cast<std::size_t>(n), 0.0);
  lag_gain_ = Eigen::VectorXd::Ones(n);  // quasi-steady: no lag
  lag_offset_ = Eigen::VectorXd::Zero(n);
  if (unsteady_) wake_ = TrailingWake(edges, points, mirror, wake_speed);
  factor(Eigen::VectorXd::Constant(n, 2.0 * std::numbers::pi));
}

void LiftingLine::start_wake() {
  wake_.reset();
  for (std::vector<double>& x : lag_x_) std::fill(x.begin(), x.end(), 0.0);
  std::fill(lag_q_.begin(), lag_q_.end(), 0.0);
  wake_.begin_step(0.0);
  set_lag_response(start_steps_.data());
}

void LiftingLine::advance_wake(double dt, const double* reduced_time_step) {
  wake_.begin_step(dt);
  set_lag_response(reduced_time_step);
}

void LiftingLine::set_lag_response(const double* ds) {
  const std::size_t n = lag_q_.size();
  detail::run_vectorised([&]() FLAPIR_INLINE_BODY {
    static_assert(kMaxWagnerTerms == 4);
    const WagnerFunction wagner = wagner_;
    const double* __restrict x[kMaxWagnerTerms] = {lag_x_[0].data(), lag_x_[1].data(), lag_x_[2].data(),
                                                   lag_x_[3].data()};
    const double* __restrict q = lag_q_.data();
    double* __restrict gain = lag_gain_.data();
    double* __restrict offset = lag_offset_.data();
    double* __restrict decay[kMaxWagnerTerms] = {lag_decay_[0].data(), lag_decay_[1].data(),
                                                 lag_decay_[2].data(), lag_decay_[3].data()};
    double* __restrict ramp[kMaxWagnerTerms] = {lag_ramp_[0].data(), lag_ramp_[1].data(),
                                                lag_ramp_[2].data(), lag_ramp_[3].data()};
#pragma omp simd
    for (std::size_t i = 0; i < n; ++i) {
      const WagnerState w{{x[0][i], x[1][i], x[2][i], x[3][i]}, q[i]};
      const WagnerState::Response r = w.response(wagner, ds[i]);
      gain[i] = r.gain;
      offset[i] = r.offset;
      for (int k = 0; k < kMaxWagnerTerms; ++k) {
        decay[k][i] = r.decay[k];
        ramp[k][i] = r.ramp[k];
      }
    }
  });
}

void LiftingLine::commit_lag() {
  const std::size_t n = lag_q_.size();
  detail::run_vectorised([&]() FLAPIR_INLINE_BODY {
    static_assert(kMaxWagnerTerms == 4);
    const double* __restrict w = downwash_.data();
    double* __restrict x[kMaxWagnerTerms] = {lag_x_[0].data(), lag_x_[1].data(), lag_x_[2].data(),
                                             lag_x_[3].data()};
    const double* __restrict decay[kMaxWagnerTerms] = {lag_decay_[0].data(), lag_decay_[1].data(),
                                                       lag_decay_[2].data(), lag_decay_[3].data()};
    const double* __restrict ramp[kMaxWagnerTerms] = {lag_ramp_[0].data(), lag_ramp_[1].data(),
                                                      lag_ramp_[2].data(), lag_ramp_[3].data()};
    double* __restrict q = lag_q_.data();
#pragma omp simd
    for (std::size_t i = 0; i < n; ++i) {
      WagnerState state{{x[0][i], x[1][i], x[2][i], x[3][i]}, q[i]};
      const WagnerState::Response r{1.0, 0.0, {decay[0][i], decay[1][i], decay[2][i], decay[3][i]},
                                    {ramp[0][i], ramp[1][i], ramp[2][i], ramp[3][i]}};
      state.commit(r, w[i]);
      for (int k = 0; k < kMaxWagnerTerms; ++k) x[k][i] = state.x[k];
      q[i] = state.q_last;
    }
  });
}

void LiftingLine::factor(const Eigen::VectorXd& slopes) {
  const auto n = static_cast<int>(chord_.size());
  const auto ld = static_cast<int>(upper_.rows());  // n rounded up to whole vectors
  // Right-looking LU with partial pivoting (Golub & Van Loan, Alg. 3.4.1), built in upper_; a
  // zero pivot leaves inf or NaN, which the iteration treats as a failed step. L's multipliers
  // go to lower_ (its unit diagonal implied) and U's diagonal to inverse_diagonal_ as
  // reciprocals, so that each matrix holds zeros wherever the other factor is. Every column loop
  // then runs over whole vectors from the one holding its first row to the padded end (or from
  // row 0 up to the vector holding its last row): the extra rows see x - 0 u = x, left exactly
  // as they are (for finite u), with no scalar remainder loops.
  // Blocked by panels of kVectorRows columns (Golub & Van Loan §3.4.4's delayed update): the
  // panel is factored column by column, then each later column receives the panel's updates in
  // one pass, every element its updates in the same order as the column-by-column algorithm,
  // so the factors are the same to the last bit, with a quarter of the loads and stores.
  double* a = upper_.data();
  double* l = lower_.data();
  int* piv = pivots_.data();
  double* inverse_diagonal = inverse_diagonal_.data();
  const double* kernel_columns = kernel().data();  // n x n, column-major
  const double* slope = slopes.data();
  const double* chord = chord_.data();
  const double* gain = lag_gain_.data();
  double* half_chord_slope = half_chord_slope_.data();
  detail::run_vectorised([&]() FLAPIR_INLINE_BODY {
    // J = I + diag(c_i a_i g_i / 2) K (the derivative of eq. 3.37 in Gamma; g_i the gain of
    // strip i's downwash lag, 1 quasi-steady) into upper_, its padding rows 0.
    double* __restrict d = half_chord_slope;
#pragma omp simd
    for (int i = 0; i < n; ++i) d[i] = 0.5 * (chord[i] * slope[i] * gain[i]);
    for (int j = 0; j < n; ++j) {
      const double* __restrict kernel_column = kernel_columns + j * n;
      double* __restrict column = a + j * ld;
#pragma omp simd
      for (int i = 0; i < ld; ++i) column[i] = i < n ? d[i] * kernel_column[i] : 0.0;
      column[j] += 1.0;
    }
    for (int k0 = 0; k0 < n; k0 += kVectorRows) {
      const int panel_end = std::min(k0 + kVectorRows, n);
      for (int k = k0; k < panel_end; ++k) {  // the panel, column by column
        // The pivot: the first row of largest magnitude at or below k (a vectorised maximum,
        // then the first row that reaches it; k when none does: a NaN in the column).
        const double* __restrict candidates = a + k * ld;
        double largest = 0.0;
#pragma omp simd reduction(max : largest)
        for (int i = k; i < n; ++i) largest = std::max(largest, std::abs(candidates[i]));
        int p = k;
        while (p < n && std::abs(candidates[p]) != largest) ++p;
        if (p == n) p = k;
        piv[k] = p;
        if (p != k) {
          for (int j = 0; j < n; ++j) std::swap(a[k + j * ld], a[p + j * ld]);
          for (int j = 0; j < k; ++j) std::swap(l[k + j * ld], l[p + j * ld]);
        }
        const double inv = 1.0 / a[k + k * ld];
        inverse_diagonal[k] = inv;
        double* __restrict pivot_column = a + k * ld;
        double* __restrict multiplier = l + k * ld;
#pragma omp simd
        for (int i = k0; i < ld; ++i) {
          multiplier[i] = i > k ? pivot_column[i] * inv : 0.0;
          pivot_column[i] = i >= k ? 0.0 : pivot_column[i];
        }
        for (int j = k + 1; j < panel_end; ++j) {
          double* __restrict column = a + j * ld;
          const double u = column[k];
#pragma omp simd
          for (int i = k0; i < ld; ++i) column[i] -= multiplier[i] * u;
        }
      }
      if (panel_end == n) break;  // (a panel short of kVectorRows columns is the last)
      // The later columns: U's panel rows by forward substitution with the panel's unit lower
      // triangle, then the panel's four updates of the rows below it.
      int j = panel_end;
      for (; j + 1 < n; j += 2) apply_lower_block_to_two(l, ld, k0, a + j * ld, a + (j + 1) * ld);
      if (j < n) apply_lower_block(l, ld, k0, a + j * ld);
    }
  });
}

void LiftingLine::solve_step() {
  const auto n = static_cast<int>(chord_.size());
  const auto ld = static_cast<int>(upper_.rows());
  const double* u = upper_.data();
  const double* l = lower_.data();
  const double* inverse_diagonal = inverse_diagonal_.data();
  const int* piv = pivots_.data();
  solve_work_.head(n) = residual_;
  solve_work_.tail(ld - n).setZero();
  double* x = solve_work_.data();
  // By blocks of kVectorRows columns, as factor(): each block's triangle in scalar, then its
  // four columns' updates of the other rows in one pass, every element its updates in the
  // column-by-column order (the same result to the last bit); a block short of kVectorRows
  // columns (the last rows) column by column.
  detail::run_vectorised([&]() FLAPIR_INLINE_BODY {
    const int full = n & ~(kVectorRows - 1);  // rows in whole blocks
    for (int k = 0; k < n; ++k) std::swap(x[k], x[piv[k]]);
    // L y = P r (L's column j: 0 at and above row j).
    for (int j0 = 0; j0 < full; j0 += kVectorRows) apply_lower_block(l, ld, j0, x);
    for (int j = full; j < n; ++j) {
      const double y = x[j];
      const double* __restrict column = l + j * ld;
      double* __restrict rows = x;
#pragma omp simd
      for (int i = full; i < ld; ++i) rows[i] -= column[i] * y;
    }
    // U x = y (U's column j: 0 from row j on).
    for (int j = n - 1; j >= full; --j) {
      const double xj = x[j] * inverse_diagonal[j];
      const int end = (j + kVectorRows - 1) & ~(kVectorRows - 1);
      const double* __restrict column = u + j * ld;
      double* __restrict rows = x;
#pragma omp simd
      for (int i = 0; i < end; ++i) rows[i] -= column[i] * xj;
      x[j] = xj;  // (after the loop, which leaves row j as it is: a scalar store just before
                  // the loop's vector loads would stall them)
    }
    for (int j0 = full - kVectorRows; j0 >= 0; j0 -= kVectorRows) {
      const double* __restrict c0 = u + j0 * ld;
      const double* __restrict c1 = c0 + ld;
      const double* __restrict c2 = c1 + ld;
      const double* __restrict c3 = c2 + ld;
      const double x3 = x[j0 + 3] * inverse_diagonal[j0 + 3];
      x[j0 + 2] -= c3[j0 + 2] * x3;
      x[j0 + 1] -= c3[j0 + 1] * x3;
      x[j0] -= c3[j0] * x3;
      const double x2 = x[j0 + 2] * inverse_diagonal[j0 + 2];
      x[j0 + 1] -= c2[j0 + 1] * x2;
      x[j0] -= c2[j0] * x2;
      const double x1 = x[j0 + 1] * inverse_diagonal[j0 + 1];
      x[j0] -= c1[j0] * x1;
      const double x0 = x[j0] * inverse_diagonal[j0];
      x[j0] = x0;
      x[j0 + 1] = x1;
      x[j0 + 2] = x2;
      x[j0 + 3] = x3;
      double* __restrict rows = x;
#pragma omp simd
      for (int i = 0; i < j0; ++i) {
        double r = rows[i];
        r -= c3[i] * x3;
        r -= c2[i] * x2;
        r -= c1[i] * x1;
        r -= c0[i] * x0;
        rows[i] = r;
      }
    }
  });
  step_ = solve_work_.head(n);
}

void LiftingLine::compute_downwash() {
  const auto n = static_cast<int>(gamma_.size());
  const double* history = unsteady_ ? wake_.history().data() : nullptr;
  detail::run_vectorised([&]() FLAPIR_INLINE_BODY {
    multiply_kernel(n, kernel().data(), gamma_.data(), history, downwash_.data());
  });
}

double LiftingLine::evaluate(const double* speed, const double* alpha_unsteady,
                             const SectionLiftCurves& lift, double* alpha_induced,
                             double* speed_ratio) {
  const Eigen::Index n = gamma_.size();
  compute_downwash();
  if (unsteady_) {
    detail::run_vectorised([&]() FLAPIR_INLINE_BODY {
      const double* __restrict gain = lag_gain_.data();
      const double* __restrict offset = lag_offset_.data();
      const double* __restrict w = downwash_.data();
      const double* __restrict sin_phi = sin_inflow_.data();
      const double* __restrict cos_phi = cos_inflow_.data();
      double* __restrict induced = alpha_induced;
      double* __restrict ratio = speed_ratio;
      double* __restrict trial = trial_alpha_.data();
      double* __restrict sin_eff = sin_effective_.data();
      double* __restrict cos_eff = cos_effective_.data();
#pragma omp simd
      for (Eigen::Index i = 0; i < n; ++i) {
        // The lagged downwash W[w] as a velocity normal to the wake's plane, added to the
        // strip's 2-D effective wind (unit speed at phi to the plane): a = W[w] / U, limited
        // below 1, turns it by alpha_i = atan2(a cos phi, 1 - a sin phi) and scales its speed
        // by h = sqrt(1 - 2 a sin phi + a^2) (model in the header).
        const double u = std::max(speed[i], kSpeedFloor);
        const double a_raw = (gain[i] * w[i] + offset[i]) / u;
        const double a_raw2 = a_raw * a_raw;
        const double limit = 1.0 + a_raw2 * a_raw2;
        const double root4 = std::sqrt(std::sqrt(limit));
        const double a = a_raw / root4;
        const double along = 1.0 - a * sin_phi[i], across = a * cos_phi[i];
        const double alpha_i = detail::atan2(across, along);
        const double h = std::sqrt(along * along + across * across);
        induced[i] = alpha_i;
        ratio[i] = h;
        trial[i] = alpha_unsteady[i] - alpha_i;
        // The effective wind's direction to the plane, (cos phi, sin phi - a) / h, each times
        // the limit's derivative da/da_raw = (1 + a_raw^4)^(-5/4) for the Jacobian (none when
        // h = 0: a = 1 against a wind normal to the plane).
        const double inv_h = h > 0.0 ? 1.0 / (h * root4 * limit) : 0.0;
        cos_eff[i] = cos_phi[i] * inv_h;
        sin_eff[i] = (sin_phi[i] - a) * inv_h;
      }
    });
  } else {
    for (Eigen::Index i = 0; i < n; ++i) {
      // The downwash angle (eq. 3.33); the speed is the strip's own.
      const double u = std::max(speed[i], kSpeedFloor);
      alpha_induced[i] = downwash_[i] / u;
      trial_alpha_[i] = alpha_unsteady[i] - alpha_induced[i];  // eq. 3.35
    }
  }
  lift.lift_all(static_cast<std::size_t>(n), trial_alpha_.data(), trial_cl_.data(), slope_.data());
  double norm = 0.0;
  for (Eigen::Index i = 0; i < n; ++i) {
    // eq. 3.37, with the effective wind's speed h U
    residual_[i] = gamma_[i] - 0.5 * speed[i] * speed_ratio[i] * chord_[i] * trial_cl_[i];
    norm = std::max(norm, std::abs(residual_[i]));
  }
  if (unsteady_) {
    // The Jacobian's slope: d(h c_l)/da = -(c_l' cos phi_eff + c_l sin phi_eff) per unit a
    // (phi_eff the effective wind's angle to the plane), where the quasi-steady line has -c_l'.
    for (Eigen::Index i = 0; i < n; ++i)
      slope_[i] = slope_[i] * cos_effective_[i] + trial_cl_[i] * sin_effective_[i];
  }
  return norm;
}

int LiftingLine::solve(const double* speed, const double* alpha_unsteady, const double* chord_angle,
                       const SectionLiftCurves& lift, double tolerance, int max_iterations,
                       double* alpha_induced, double* speed_ratio) {
  // Start from the circulation extrapolated linearly from the last two solutions; where
  // that does not converge (past stall the equations can have several solutions, and the
  // extrapolation can start near another), start again from the last solution.
  converged_ = false;
  if (unsteady_) {
    // Each strip's 2-D wind's angle to the wake's plane, phi = alpha_unsteady - chord angle.
    detail::run_vectorised([&]() FLAPIR_INLINE_BODY {
      const std::size_t n = static_cast<std::size_t>(gamma_.size());
      double* __restrict phi = inflow_.data();
#pragma omp simd
      for (std::size_t i = 0; i < n; ++i) phi[i] = alpha_unsteady[i] - chord_angle[i];
      detail::sincos_each(n, phi, sin_inflow_.data(), cos_inflow_.data());
    });
  } else {
    // The quasi-steady line's h = 1, once per solve (each evaluation reads it).
    std::fill(speed_ratio, speed_ratio + gamma_.size(), 1.0);
  }
  last_solution_ = gamma_;
  int iterations = 0;
  if (solutions_ >= 2) {
    gamma_ = 2.0 * last_solution_ - solution_before_;
    iterations =
        newton(speed, alpha_unsteady, lift, tolerance, max_iterations, alpha_induced, speed_ratio);
  }
  if (!converged_) {
    gamma_ = last_solution_;
    iterations +=
        newton(speed, alpha_unsteady, lift, tolerance, max_iterations, alpha_induced, speed_ratio);
  }
  solution_before_.swap(last_solution_);  // (last_solution_ is set again by the next solve)
  ++solutions_;
  if (unsteady_) {
    // The step's downwash at the solution (every assignment of gamma_ is followed by
    // evaluate(), so downwash_ is that of the returned circulation) enters the wake and each
    // strip's lag.
    wake_.end_step(gamma_);
    commit_lag();
  }
  return iterations;
}

int LiftingLine::newton(const double* speed, const double* alpha_unsteady,
                        const SectionLiftCurves& lift, double tolerance, int max_iterations,
                        double* alpha_induced, double* speed_ratio) {
  converged_ = false;
  double norm = evaluate(speed, alpha_unsteady, lift, alpha_induced, speed_ratio);
  double last_norm = std::numeric_limits<double>::infinity();
  double best_norm = std::numeric_limits<double>::infinity();
  int best_iteration = 0;
  for (int iteration = 0;; ++iteration) {
    if (norm <= tolerance * gamma_.cwiseAbs().maxCoeff()) {
      converged_ = true;
      return iteration;
    }
    if (norm < best_norm) {
      if (norm < kProgress * best_norm) best_iteration = iteration;
      best_norm = norm;
      best_ = gamma_;
    }
    // Stagnation (past stall the lift curve can be non-monotonic and the equations without a
    // solution near the start): no real progress for kStagnation iterations ends the attempt.
    const bool stagnant = iteration - best_iteration >= kStagnation;
    if (!std::isfinite(norm) || iteration >= max_iterations || stagnant) {
      // Not converged: the step goes on with the iterate of smallest residual (documented
      // fallback; counted by the caller through converged()).
      if (std::isfinite(best_norm)) {
        gamma_ = best_;
        evaluate(speed, alpha_unsteady, lift, alpha_induced, speed_ratio);
      }
      return iteration;
    }
    // Jacobian from the current slopes when the stored one no longer gives fast convergence.
    if (norm > kSlowConvergence * last_norm) factor(slope_);
    last_norm = norm;
    solve_step();
    // Backtracking: past c_l,max the slopes jump, and a full step can overshoot.
    previous_ = gamma_;
    double lambda = 1.0;
    for (int halving = 0;; ++halving) {
      gamma_ = previous_ - lambda * step_;
      const double trial = evaluate(speed, alpha_unsteady, lift, alpha_induced, speed_ratio);
      if (trial < norm || halving == kMaxHalvings) {
        norm = trial;
        break;
      }
      lambda *= 0.5;
    }
  }
}

}  // namespace flapir
