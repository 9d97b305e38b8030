// Unsteady wake of a lifting line: the downwash of its 3-D wake, carrying the history of the
// spanwise circulation (model.md §3): trailing vortex filaments whose strength varies along
// them, and the 3-D correction of the strips' 2-D shed wake.
//
// References
//  [1] H. J. A. Bird, K. Ramesh, "Unsteady lifting-line theory and the influence of wake
//      vorticity on aerodynamic loads", Theor. Comput. Fluid Dyn. 35, 2021 (unsteady lifting
//      lines with the complete 3-D wake and with its streamwise vorticity only, the inner
//      solution being 2-D unsteady thin-airfoil theory; compared there with Euler CFD).
//  [2] P. D. Sclavounos, "An unsteady lifting-line theory", J. Eng. Math. 21, 1987 (the outer
//      solution: the 3-D wake's downwash minus the 2-D inner solution's own shed wake).
//  [3] J. Boutet, G. Dimitriadis, "Unsteady lifting line theory using the Wagner function for
//      the aerodynamic and aeroelastic modeling of 3D wings", Aerospace 5(3), 2018 (the time-
//      domain form: the 3-D downwash enters each strip's Wagner integral).
//  [4] J. Katz, A. Plotkin, Low-Speed Aerodynamics, 2nd ed., CUP 2001, eq. 2.68 (Biot-Savart
//      law of a straight vortex segment).
//
// Why this model. The quasi-steady lifting line applies the downwash of a steady trailing
// sheet of the current circulation at every step; a flapping wing's trailing vorticity instead
// varies along the wake with the circulation it was shed with, and the downwash of its far part
// partly cancels. Each strip's Wagner response already holds its own shed (spanwise) vorticity,
// as infinite 2-D lines; the complete unsteady lifting line [1, 2] adds, as a downwash entering
// that 2-D response [3], the 3-D wake's downwash minus the 2-D lines'. In the time domain it
// needs no frequency-domain kernel, so it holds for any motion, in stall and in hover. With the
// trailing vorticity alone (the streamwise-only variant of [1]) the flapping wing of
// tests/trailing_wake_test.cpp gave 11-14 % too little thrust against a vortex-lattice method;
// with the shed correction, 2-5 %.
//
// The model. Each strip edge j (strength G_j = Gamma_j - Gamma_{j-1} at time t, positive for
// circulation rising outward; with the mirror, its image at -e_j with -G_j) trails a straight
// filament in the wing's plane, along the flow, whose element at distance x behind the line
// carries the edge strength of the time at which it left it. A filament of length X at lateral
// distance d from a control point abreast its start induces there (G / 4 pi d) X / sqrt(X^2 +
// d^2) [4]. Strip m's shed vorticity at distance x, (dGamma_m/dt) / U per unit length, spans only
// [e_m, e_m+1]: a spanwise segment from a to b (relative to the point) induces (1 / 4 pi x) (b /
// sqrt(b^2 + x^2) - a / sqrt(a^2 + x^2)) per unit strength; summed over the strips, less the
// strip's own infinite line, what is left sits at the edges, where the shed strength jumps by
// dG_j/dt / U: -(G / 4 pi d) g(u) / u per edge, g(u) = 1 - 1 / sqrt(1 + u^2), u = x / |d|. Both
// grow at the edge's convection speed U_j, the mean speed of the edge through the air over a
// cycle (given by the caller: Wing takes the cycle mean of sqrt(V_inf^2 + u_j^2), u_j the edge's
// speed from flap and sweep), so that the wake unrolls the path the edge has flown, in forward
// flight and in hover alike. Superposing the history, the downwash at control point i is
//     w_i(t) = sum_(j, image) c_ij int dG_j(tau) Phi(U_j (t - tau) / |d_ij|),
//     Phi(u) = u / sqrt(1 + u^2) - (sqrt(1 + u^2) - 1) / (u sqrt(1 + u^2)),
// c_ij = sign / (4 pi d_ij): the Duhamel integral of an indicial response, like Wagner's. Phi
// rises from 0 (a new wake induces nothing) to 1 as 1 - 1/u: the 3-D wake cancels the 2-D shed
// wake's slow 1/s tail. With Phi(u) ~= 1 - sum_k A_k exp(-beta_k u) (kTrailingKernel) each pair
// (edge, control point) carries one state per term, advanced exactly for G piecewise linear in
// time between steps (the recurrence of WagnerState); with constant convection speeds and time
// step its factors are constant, computed once. Memory and work per step are 2 n (n + 1) K for
// n strips, fixed at construction, and the time loop allocates nothing. A steady circulation
// gives the quasi-steady lifting line's downwash exactly (Phi -> 1): the steady limit is
// Prandtl's.
//
// Assumptions: a planar wake without roll-up or self-induction (the prescribed wake of a
// vortex-lattice code, unrolled: the flap angle's tilt of the older wake is not modelled), whose
// downwash is normal to the wing's plane (lifting_line.hpp adds it to each strip's wind as a
// vector); no
// spanwise convection; the shed vorticity far from the line (x >> c) as a line at distance x;
// a convection speed constant over the cycle (with each edge's instantaneous speed instead, the
// trailing-only wake of the flapping cases moved by under 0.7 % and 0.2 deg); the bound vortex
// induces nothing on its own line (straight line). At an impulsive start the wake has no length
// and the wing starts as 2-D strips.
#pragma once

#include <Eigen/Dense>
#include <vector>

namespace flapir {

// Phi(u) (above) as 1 - sum_k A_k exp(-beta_k u), sum A_k = 1 (Phi(0) = 0 exact).
inline constexpr int kTrailingTerms = 3;
struct TrailingKernel {
  double A[kTrailingTerms];
  double beta[kTrailingTerms];
};
// Fitted for the least largest deviation over u in [0, 10^4] (tests/trailing_wake_test.cpp
// bounds it).
extern const TrailingKernel kTrailingKernel;

class TrailingWake {
 public:
  TrailingWake() = default;
  // Strip edges `edges` (n+1, increasing, m from the symmetry plane) and control points
  // `points` (n, m); `mirror` adds the image wing's filaments (as LiftingLine); each edge's
  // filament grows at `convection_speed[j]` (m/s, >= 0, n+1 values).
  TrailingWake(const std::vector<double>& edges, const std::vector<double>& points, bool mirror,
               const std::vector<double>& convection_speed);

  // Forgets the wake (an impulsive start follows).
  void reset();
  // Prepares a step of dt (s; 0 at the impulsive start): afterwards the step's downwash (m/s) at
  // the control points is immediate() * Gamma + history(), Gamma the strips' circulation at the
  // end of the step. The step's factors are recomputed only when dt changes.
  void begin_step(double dt);
  const Eigen::MatrixXd& immediate() const { return immediate_; }
  const Eigen::VectorXd& history() const { return history_; }
  // Records the step's solved circulation (n values, m^2/s) into the wake (its term enters the
  // states at the next begin_step).
  void end_step(const Eigen::VectorXd& gamma);

  // The memory a wake of `strips` strips holds (bytes; its bound: fixed at construction).
  static double memory_bytes(int strips, bool mirror);

 private:
  // The factors of a step of dt: decay_k, ramp_k and the immediate kernel.
  void set_step(double dt);
  // Pairs (edge j, image, control point i), ordered by edge, then image, then point: the
  // point index runs fastest so that the loops vectorise.
  int edges_ = 0, images_ = 1;
  int first_edge_ = 0;  // 1 when the mirror's root edge (on the symmetry plane) is left out
  std::vector<double> speed_;                    // U_j, m/s
  std::vector<double> coefficient_;              // c = sign / (4 pi d), 1/m
  std::vector<double> distance_;                 // |d|, m
  std::vector<double> state_[kTrailingTerms];    // Z_k less the last step's ramp_k G_j, m^2/s
  std::vector<double> decay_[kTrailingTerms];    // e^-z, z = beta_k U_j dt / |d|, for step_dt_
  std::vector<double> ramp_[kTrailingTerms];     // A_k (1 - e^-z) / z, for step_dt_
  double step_dt_ = -1.0;                        // the dt of the factors (none yet: -1)
  std::vector<double> last_strength_;            // G_j at the last step (n+1)
  std::vector<double> strength_;                 // work: G_j of the solved step
  Eigen::MatrixXd immediate_;                    // d w / d Gamma for step_dt_, 1/m
  Eigen::VectorXd history_;                      // downwash of the wake's past, m/s
};

}  // namespace flapir
