// Nonlinear numerical lifting line solved by Newton's method (model.md §3).
//
// References
//  [1] J. D. Anderson, Fundamentals of Aerodynamics, §5.4-5.5 (Prandtl's lifting line, the
//      nonlinear numerical method of Anderson, Corda & Van Wie); thesis eqs. 3.33-3.38.
//  [2] W. F. Phillips, D. O. Snyder, "Modern adaptation of Prandtl's classic lifting-line
//      theory", J. Aircraft 37(4), 2000 (Newton solution of the nonlinear system).
//
// Discretisation: the wing line is cut into strips with constant circulation Gamma_n; a
// semi-infinite trailing vortex of strength Gamma_right - Gamma_left leaves each strip edge.
// The induced angle at strip centre eta_n is alpha_i = (1 / (4 pi U_n)) sum_k dGamma_k /
// (eta_n - eta_k), the discrete form of eq. 3.33 with the local speed U_n in place of V_inf (so
// that hover works). Mirror mode adds the image wing's trailing vortices (Gamma(-eta) = Gamma(eta)).
// Equations solved: F_n(Gamma) = Gamma_n - 1/2 U_n c_n c_l(alpha_unsteady,n - alpha_i,n) = 0,
// c_l the section's lift curve (the static polar, or dynamic stall with its lagged states held).
// Newton with Jacobian J = I + diag(1/2 c_n c_l'(alpha_eff,n)) K; the linear-range Jacobian
// (slope 2 pi) is factored once, and refactored with the actual slopes when convergence slows;
// steps are halved when they do not reduce the residual (past stall).
// Control points: at the strip's midpoint in the cosine variable for cosine strips (Lan's
// semicircle rule, which makes the discrete sum converge at second order).
//
// With the unsteady wake (flapir/physics/trailing_wake.hpp) the downwash is that of the 3-D wake
// carrying the circulation's history, w = K_0 Gamma + w_past, and it enters
// each strip's Wagner integral as a plunge velocity does (Boutet & Dimitriadis 2018): the angle
// the strip sees is alpha_unsteady - alpha_i, W[w] being the Wagner-lagged value of w (one
// WagnerState per strip, affine in this step's w). The wake lies in the wing's plane, so its
// downwash is a velocity normal to that plane; it adds to the strip's 2-D effective wind
// (speed U at phi = alpha_unsteady - theta to the plane, theta the chord's angle to it) as a
// vector, the Kutta-Joukowski form of Phillips & Snyder [2]: with a = W[w] / U the wind turns
// by alpha_i = atan2(a cos phi, 1 - a sin phi) and its speed becomes h U,
// h = sqrt(1 - 2 a sin phi + a^2), so that F_n = Gamma_n - 1/2 h U_n c_n c_l and the section's
// circulatory loads go with (h U)^2. For small angles this is alpha_i = a, h = 1; where a
// flapping strip's wind is steep to the plane (38 deg at the tip of tests/trailing_wake_test.cpp's
// k = 0.3 case) a rotation of the wind would change its part along the plane, which a normal
// downwash leaves alone: the rotation put that case's mean lift 6.5 % above the vortex-lattice
// method's, the vector form 3.35 % (the steady offset at aspect ratio 10 is 3.1-3.3 %). a enters
// limited smoothly below 1, as a_raw / (1 + a_raw^4)^(1/4) (under 0.04 % for |a_raw| <= 0.2):
// where the wind vanishes (hover's stroke reversal) a strip would otherwise fly in its own
// downwash, h -> |a|, and the equations have no unique solution. The equations and the Newton
// iteration are the same, with K_0, the lag's gain, the limit's derivative and
// d(h c_l)/da = -(c_l' cos phi_eff + c_l sin phi_eff) (phi_eff the effective wind's angle to
// the plane) in the Jacobian. The quasi-steady line keeps the thesis's form (alpha_i = w / U,
// h = 1: eqs. 3.33-3.37).
#pragma once

#include <Eigen/Dense>
#include <vector>

#include "flapir/physics/airfoil_polar.hpp"
#include "flapir/physics/trailing_wake.hpp"
#include "flapir/physics/wagner.hpp"

namespace flapir {

// Strip edges (n+1) and control points (n) on [0, length].
struct StripLayout {
  std::vector<double> edges, points;
};
// Uniform strips (points at midpoints), or cosine strips with points at the midpoints of the
// cosine variable: clustered at both ends when `both_ends`, else toward `length` only (a half
// wing that continues into its mirror image at 0, i.e. cosine spacing over the full span).
StripLayout strip_layout(double length, int n, bool cosine, bool both_ends);

// The section lift curves a lifting line solves with: c_l and its slope dc_l/dalpha of strips
// 0..n-1 (n = the lifting line's strips) at trial effective angles alpha_eff (rad), into cl and
// slope. Evaluations hold every other state.
class SectionLiftCurves {
 public:
  virtual ~SectionLiftCurves() = default;
  virtual void lift_all(std::size_t n, const double* alpha_eff, double* cl, double* slope) const = 0;
};

// One static polar for every strip.
class PolarLiftCurves final : public SectionLiftCurves {
 public:
  explicit PolarLiftCurves(const AirfoilPolar& polar) : polar_(polar) {}
  void lift_all(std::size_t n, const double* alpha_eff, double* cl, double* slope) const override;

 private:
  const AirfoilPolar& polar_;
};

class LiftingLine {
 public:
  LiftingLine() = default;
  // Strip edges `edges` (size n+1, increasing, distance from the symmetry plane in m), control
  // points `points` (size n, one inside each strip, m), strip chords (size n, m); `mirror`
  // adds the image wing. Throws std::invalid_argument on bad sizes.
  // Non-empty `wake_speed` (n+1 values, m/s: each edge's convection speed) replaces the
  // steady trailing sheet by the unsteady wake, whose downwash is lagged with `wagner`
  // (the sections' Wagner function); it then needs start_wake() or advance_wake() before each
  // solve().
  LiftingLine(const std::vector<double>& edges, const std::vector<double>& points,
              const std::vector<double>& chords, bool mirror,
              const std::vector<double>& wake_speed = {},
              const WagnerFunction& wagner = kAccurateWagner);

  bool unsteady_wake() const { return unsteady_; }
  // Unsteady wake: an impulsive start (no wake).
  void start_wake();
  // Unsteady wake: a step of dt (s) over which each strip's reduced time advanced by
  // `reduced_time_step` (n values: the sections' ds, 2/c int U dt).
  void advance_wake(double dt, const double* reduced_time_step);

  // Solves for the circulation given each strip's speed U_n (m/s), unsteady angle (rad) and
  // lift curve (`lift`, e.g. a SectionArray with dynamic stall). It starts from the
  // circulation extrapolated linearly from the last two solutions (since reset()), and, if
  // that does not converge, again from the last solution. Writes the induced angles (rad)
  // into `alpha_induced` (size n, preallocated). Returns the Newton iterations used (each
  // start capped at max_iterations, or fewer when 6 iterations in a row bring no 1 %
  // progress); converged() says whether the tolerance was met; if not, the circulation and
  // induced angles are those of the second start's iterate with the smallest residual.
  // Writes each strip's effective wind speed over its 2-D one, h (above; 1 for the
  // quasi-steady line), into `speed_ratio` (size n, preallocated), with the same contract.
  // Allocates nothing.
  // With the unsteady wake the solution is then recorded in the wake and the lag states.
  // `chord_angle` (n values, rad): each strip's chord angle to the wing's plane (the wake's),
  // nose up, so that its wind's angle to the plane is alpha_unsteady - chord_angle; used by the
  // unsteady wake's vector downwash only.
  int solve(const double* speed, const double* alpha_unsteady, const double* chord_angle,
            const SectionLiftCurves& lift, double tolerance, int max_iterations,
            double* alpha_induced, double* speed_ratio);

  bool converged() const { return converged_; }
  // Circulation of the last solution, m^2/s.
  const Eigen::VectorXd& circulation() const { return gamma_; }
  // Influence matrix of the steady trailing sheet: induced downwash velocity (m/s) at strip n
  // per unit Gamma_m.
  const Eigen::MatrixXd& influence() const { return k_; }
  void reset() {
    gamma_.setZero();
    solutions_ = 0;
  }

 private:
  // The Jacobian at `slopes` (dc_l/dalpha per strip), factored into upper_, lower_,
  // inverse_diagonal_ and pivots_.
  void factor(const Eigen::VectorXd& slopes);
  // step_ = J^-1 residual_ with the last factor().
  void solve_step();
  // Newton's iteration from the current circulation (the contract of solve, one start).
  int newton(const double* speed, const double* alpha_unsteady, const SectionLiftCurves& lift,
             double tolerance, int max_iterations, double* alpha_induced, double* speed_ratio);
  // downwash_ = the downwash of the current Gamma: kernel() Gamma, plus the wake's history.
  void compute_downwash();
  // Residual F(Gamma) at the current Gamma into residual_, slopes, induced angles and (with
  // the unsteady wake) speed ratios; max |F|. The quasi-steady line reads the ratios solve()
  // set to 1.
  double evaluate(const double* speed, const double* alpha_unsteady, const SectionLiftCurves& lift,
                  double* alpha_induced, double* speed_ratio);
  // The downwash's dependence on the circulation in this step: k_, or the wake's K_0.
  const Eigen::MatrixXd& kernel() const { return unsteady_ ? wake_.immediate() : k_; }
  // Each strip's lag response for reduced-time steps `ds` (n values; 0 at the start).
  void set_lag_response(const double* ds);
  // The step's lag, to the downwash of the solution (WagnerState::commit per strip).
  void commit_lag();
  Eigen::MatrixXd k_;         // downwash influence, 1/m
  // Unsteady wake: the wake, each strip's Wagner lag of its downwash and this step's response
  // of it (W[w] = gain w + offset; quasi-steady: gain 1, offset 0).
  bool unsteady_ = false;
  TrailingWake wake_;
  WagnerFunction wagner_ = kAccurateWagner;
  // (The lag as arrays over the strips, so that its loops vectorise: deficiencies per Wagner
  // term and last input; the response's decay and ramp per term, gain and offset.)
  std::vector<double> lag_x_[kMaxWagnerTerms], lag_q_;
  std::vector<double> start_steps_;  // n zeros: the reduced-time steps of the impulsive start
  std::vector<double> lag_decay_[kMaxWagnerTerms], lag_ramp_[kMaxWagnerTerms];
  Eigen::VectorXd lag_gain_, lag_offset_;
  Eigen::VectorXd chord_, gamma_, previous_, best_, residual_, step_, downwash_, slope_;
  Eigen::VectorXd half_chord_slope_, trial_alpha_, trial_cl_;
  // Unsteady wake: each strip's 2-D wind's angle phi to the wake's plane, its sine and cosine
  // (set per solve), and the effective wind's cosine and sine to the plane times the limit's
  // derivative (per evaluation, the Jacobian's weights of c_l' and c_l).
  Eigen::VectorXd inflow_, sin_inflow_, cos_inflow_, sin_effective_, cos_effective_;
  // The Jacobian's LU factors with partial pivoting and the row swapped with each row k (a
  // hand-written factorisation: at 20 strips Eigen's PartialPivLU took a quarter of an
  // evaluation with dynamic stall). Column-major, rows padded to whole vectors (the padding
  // 0): U strictly above its diagonal in upper_ (0 elsewhere) with 1 / U_kk in
  // inverse_diagonal_; L strictly below its unit diagonal in lower_ (0 elsewhere).
  Eigen::MatrixXd upper_, lower_;
  Eigen::VectorXd inverse_diagonal_;
  Eigen::VectorXd solve_work_;  // the substitutions' padded vector
  std::vector<int> pivots_;
  bool converged_ = false;
  Eigen::VectorXd last_solution_, solution_before_;  // the last two solutions (predictor)
  int solutions_ = 0;                                // solves since reset()
};

}  // namespace flapir
