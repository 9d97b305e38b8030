// Nonlinear numerical lifting line, Newton solution (model.md §3).
#include "flapir/lifting_line.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace flapir {

namespace {
constexpr double kSpeedFloor = 1e-9;  // m/s; see UnsteadySection
// Refactor the Jacobian when a Newton step reduces the residual by less than this factor.
constexpr double kSlowConvergence = 0.25;
}  // namespace

LiftingLine::LiftingLine(const std::vector<double>& edges, const std::vector<double>& chords,
                         bool mirror) {
  const auto n = static_cast<Eigen::Index>(chords.size());
  if (n < 1 || edges.size() != chords.size() + 1)
    throw std::invalid_argument("lifting line: need n chords and n+1 strip edges");
  k_.resize(n, n);
  const double inv4pi = 1.0 / (4.0 * std::numbers::pi);
  for (Eigen::Index i = 0; i < n; ++i) {
    const double eta = 0.5 * (edges[i] + edges[i + 1]);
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
  step_.resize(n);
  downwash_.resize(n);
  slope_.resize(n);
  half_chord_slope_.resize(n);
  jacobian_.resize(n, n);
  lu_ = Eigen::PartialPivLU<Eigen::MatrixXd>(n);
  factor(Eigen::VectorXd::Constant(n, 2.0 * std::numbers::pi));
}

void LiftingLine::factor(const Eigen::VectorXd& slopes) {
  half_chord_slope_ = 0.5 * chord_.cwiseProduct(slopes);
  jacobian_ = half_chord_slope_.asDiagonal() * k_;
  jacobian_.diagonal().array() += 1.0;
  lu_.compute(jacobian_);
}

int LiftingLine::solve(const double* speed, const double* alpha_unsteady,
                       const AirfoilPolar& polar, double tolerance, int max_iterations,
                       double* alpha_induced) {
  const Eigen::Index n = gamma_.size();
  double last_norm = 0.0;
  converged_ = false;
  int iteration = 0;
  for (;; ++iteration) {
    downwash_.noalias() = k_ * gamma_;
    double norm = 0.0, scale = 0.0;
    for (Eigen::Index i = 0; i < n; ++i) {
      const double u = std::max(speed[i], kSpeedFloor);
      const double alpha_i = downwash_[i] / u;
      const PolarPoint pp = polar.lookup(alpha_unsteady[i] - alpha_i);
      residual_[i] = gamma_[i] - 0.5 * speed[i] * chord_[i] * pp.cl;  // eq. 3.37
      slope_[i] = pp.cl_slope;
      alpha_induced[i] = alpha_i;
      norm = std::max(norm, std::abs(residual_[i]));
      scale = std::max(scale, std::abs(gamma_[i]));
    }
    if (norm <= tolerance * scale || !std::isfinite(norm)) {
      converged_ = std::isfinite(norm);
      return iteration;
    }
    if (iteration >= max_iterations) return iteration;
    if (iteration > 0 && norm > kSlowConvergence * last_norm) factor(slope_);
    last_norm = norm;
    step_.noalias() = lu_.solve(residual_);
    gamma_ -= step_;
  }
}

}  // namespace flapir
