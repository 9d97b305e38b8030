// Unsteady wake of a lifting line (see the header for the model and its sources).
#include "flapir/physics/trailing_wake.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "flapir/physics/wagner.hpp"
#include "vector_dispatch.hpp"

namespace flapir {

// Minimax fit (linear programme for the amplitudes, rates by Nelder-Mead) on 600 points of
// u in [0, 10^4] spaced evenly in log u, sum A = 1 imposed: within 6.62e-3 of Phi on [0, 10^5]
// (four terms would give 2.9e-3). The slowest term (beta = 0.0022) follows Phi's 1 - 1/u.
const TrailingKernel kTrailingKernel{
    {0.015305533290230284, 0.2294935104719691, 1.0 - 0.015305533290230284 - 0.2294935104719691},
    {0.0022351792744681426, 0.09806831088565272, 0.7182883554173114}};

TrailingWake::TrailingWake(const std::vector<double>& edges, const std::vector<double>& points,
                           bool mirror, const std::vector<double>& convection_speed)
    : speed_(convection_speed) {
  const std::size_t n = points.size();
  if (n < 1 || edges.size() != n + 1 || convection_speed.size() != n + 1)
    throw std::invalid_argument("trailing wake: need n points, n+1 strip edges and edge speeds");
  images_ = mirror ? 2 : 1;
  // With the mirror, an edge on the symmetry plane and its image cancel: it is left out.
  first_edge_ = mirror && edges[0] == 0.0 ? 1 : 0;
  edges_ = static_cast<int>(n) + 1;
  const double inv4pi = 1.0 / (4.0 * std::numbers::pi);
  for (int j = first_edge_; j < edges_; ++j) {
    for (int image = 0; image < images_; ++image) {
      for (std::size_t i = 0; i < n; ++i) {
        // Real filament at e_j with G_j; image at -e_j with -G_j (Gamma(-eta) = Gamma(eta)).
        const double d = image == 0 ? points[i] - edges[j] : points[i] + edges[j];
        const double sign = image == 0 ? 1.0 : -1.0;
        coefficient_.push_back(sign * inv4pi / d);
        distance_.push_back(std::abs(d));
      }
    }
  }
  const std::size_t pairs = coefficient_.size();
  for (int k = 0; k < kTrailingTerms; ++k) {
    state_[k].assign(pairs, 0.0);
    decay_[k].assign(pairs, 0.0);
    ramp_[k].assign(pairs, 0.0);
  }
  last_strength_.assign(static_cast<std::size_t>(edges_), 0.0);
  strength_.assign(static_cast<std::size_t>(edges_), 0.0);
  immediate_ = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(n));
  history_ = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(n));
}

double TrailingWake::memory_bytes(int strips, bool mirror) {
  const double n = strips, pairs = (mirror ? 2.0 : 1.0) * n * (n + 1.0);
  // Per pair: coefficient, distance, and per term state, decay and ramp; the immediate kernel;
  // per edge speed and strengths.
  return 8.0 * (pairs * (2.0 + 3.0 * kTrailingTerms) + n * n + n + 3.0 * (n + 1.0));
}

void TrailingWake::reset() {
  for (int k = 0; k < kTrailingTerms; ++k) std::fill(state_[k].begin(), state_[k].end(), 0.0);
  std::fill(last_strength_.begin(), last_strength_.end(), 0.0);
}

void TrailingWake::set_step(double dt) {
  // Z_k(t) = e Z_k(t - dt) + A_k ((1 - e) / z) (G(t) - G(t - dt)), z = beta_k U_j dt / |d|
  // (exact for G linear in time over the step), e = exp(-z).
  const auto n = static_cast<std::size_t>(history_.size());
  immediate_.setZero();
  std::size_t p = 0;
  for (int j = first_edge_; j < edges_; ++j) {
    const double advance = speed_[static_cast<std::size_t>(j)] * dt;  // the filament's growth
    for (int image = 0; image < images_; ++image) {
      for (std::size_t i = 0; i < n; ++i, ++p) {
        double immediate = 1.0;
        for (int k = 0; k < kTrailingTerms; ++k) {
          const double z = kTrailingKernel.beta[k] * advance / distance_[p];
          const double e = std::exp(-z);
          const double ramp = kTrailingKernel.A[k] *
                              WagnerState::ramp_factor(z, e, z > 0.0 ? 1.0 / z : 0.0);
          decay_[k][p] = e;
          ramp_[k][p] = ramp;
          immediate -= ramp;
        }
        // G_j = Gamma_j - Gamma_{j-1}: edge j's pair adds to d w_i / d Gamma_j and subtracts
        // from d w_i / d Gamma_{j-1}.
        const double influence = coefficient_[p] * immediate;
        const auto row = static_cast<Eigen::Index>(i);
        if (j < edges_ - 1) immediate_(row, j) += influence;
        if (j > 0) immediate_(row, j - 1) -= influence;
      }
    }
  }
  step_dt_ = dt;
}

void TrailingWake::begin_step(double dt) {
  const auto n = static_cast<std::size_t>(history_.size());
  // state_ holds Z_k(t - dt) less the last solved step's own term ramp_k G(t - dt) (end_step
  // leaves it out; after reset() G is 0). That term belongs to the last step's factors: when
  // the step changes, it is added with them before they change; otherwise it is added in the
  // pass below, together with this step's term in G(t - dt).
  const bool new_factors = dt != step_dt_;
  if (new_factors) {
    for (int k = 0; k < kTrailingTerms; ++k) {
      for (int j = first_edge_; j < edges_; ++j) {
        const double g = last_strength_[static_cast<std::size_t>(j)];
        for (int image = 0; image < images_; ++image) {
          const std::size_t block = (static_cast<std::size_t>(j - first_edge_) * images_ + image) * n;
          for (std::size_t i = 0; i < n; ++i) state_[k][block + i] += ramp_[k][block + i] * g;
        }
      }
    }
    set_step(dt);
  }
  history_.setZero();
  detail::run_vectorised([&]() FLAPIR_INLINE_BODY {
    static_assert(kTrailingTerms == 3);
    double* __restrict history = history_.data();
    for (int j = first_edge_; j < edges_; ++j) {
      const double last = last_strength_[static_cast<std::size_t>(j)];
      const double carry = new_factors ? 0.0 : last;  // the last step's term, if not added above
      for (int image = 0; image < images_; ++image) {
        const std::size_t block = (static_cast<std::size_t>(j - first_edge_) * images_ + image) * n;
        const double* __restrict c = coefficient_.data() + block;
        const double* __restrict e0 = decay_[0].data() + block;
        const double* __restrict e1 = decay_[1].data() + block;
        const double* __restrict e2 = decay_[2].data() + block;
        const double* __restrict g0 = ramp_[0].data() + block;
        const double* __restrict g1 = ramp_[1].data() + block;
        const double* __restrict g2 = ramp_[2].data() + block;
        double* __restrict z0 = state_[0].data() + block;
        double* __restrict z1 = state_[1].data() + block;
        double* __restrict z2 = state_[2].data() + block;
#pragma omp simd
        for (std::size_t i = 0; i < n; ++i) {
          // The part of Z_k(t) known before the solve, Z_k' = e Z_k(t - dt) - ramp_k G(t - dt);
          // then w_i = sum c (G(t) - sum_k Z_k(t)) = sum c ((1 - sum_k ramp_k) G(t) - sum_k Z_k').
          z0[i] = e0[i] * (z0[i] + g0[i] * carry) - g0[i] * last;
          z1[i] = e1[i] * (z1[i] + g1[i] * carry) - g1[i] * last;
          z2[i] = e2[i] * (z2[i] + g2[i] * carry) - g2[i] * last;
          history[i] -= c[i] * (z0[i] + z1[i] + z2[i]);
        }
      }
    }
  });
}

void TrailingWake::end_step(const Eigen::VectorXd& gamma) {
  const auto n = static_cast<std::size_t>(gamma.size());
  for (std::size_t j = 0; j <= n; ++j)
    strength_[j] = (j < n ? gamma[static_cast<Eigen::Index>(j)] : 0.0) -
                   (j > 0 ? gamma[static_cast<Eigen::Index>(j - 1)] : 0.0);
  last_strength_.swap(strength_);
  // Z_k(t) = Z_k' + ramp_k G(t): the term is added by the next begin_step.
}

}  // namespace flapir
