// One wing: blade-element kinematics (thesis eqs. 3.1-3.8), sections and lifting line.
//
// Wing frame (model.md §1): span axis e_s = Rz(Lambda) Rx(beta) y = (cos b sin L, cos b cos L,
// -sin b); before pitch the chord axis is e_c0 = (cos L, -sin L, 0) and the upper normal
// e_n0 = d e_s / d beta = (-sin b sin L, -sin b cos L, -cos b). Pitch theta rotates the section
// nose-up about e_s: e_c = cos(theta) e_c0 + sin(theta) e_n0, e_n = -sin(theta) e_c0 +
// cos(theta) e_n0. Frame angular velocity omega = -Lambdadot z - betadot e_c0 + thetadot e_s.
// Element velocity r de_s/dt and acceleration r d2e_s/dt2 are analytic in the angle rates.
//
// Body motion (model.md §1): the body origin heaves by h(t) perpendicular to the flight path (up
// positive) and the body pitches nose-up by theta_b(t), so the body axes are inclined by
// phi = gamma + theta_b to the flight path and turn at omega_b = (0, q, 0), q = theta_b dot.
// Everything is written in body-axes components. The air velocity relative to the body origin
// is V_b = (-V cos phi - hdot sin phi, 0, -V sin phi + hdot cos phi); relative to the element
// at p = root + r e_s it is W = A - r S with A = V_b - omega_b x root and
// S = de_s/dt + omega_b x e_s (the span axis's rate in the flight-path frame). Their rates in
// body components: dA/dt = dV_b/dt - qdot_b x root, dS/dt = d2e_s/dt2 + qdot_b x e_s +
// omega_b x de_s/dt. The section's rate of rotation about e_s gains omega_b . e_s.
#include "flapir/physics/wing.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "vector_dispatch.hpp"

namespace flapir {

namespace {
constexpr double kDeg = std::numbers::pi / 180.0;

double chord_at(const WingGeometry& g, double x) {  // x = r / R in [0, 1]
  switch (g.planform) {
    case Planform::kRectangular:
      return g.root_chord;
    case Planform::kTapered:
      return g.root_chord * (1.0 - (1.0 - g.taper_ratio) * x);
    case Planform::kElliptic:
      return g.root_chord * std::sqrt(std::max(0.0, 1.0 - x * x));
    case Planform::kTabulated: {
      const auto& t = g.chord_table;
      if (x <= t.front().r_over_R) return t.front().chord;
      for (std::size_t i = 1; i < t.size(); ++i) {
        if (x <= t[i].r_over_R) {
          const double w = (x - t[i - 1].r_over_R) / (t[i].r_over_R - t[i - 1].r_over_R);
          return t[i - 1].chord + w * (t[i].chord - t[i - 1].chord);
        }
      }
      return t.back().chord;
    }
  }
  return g.root_chord;
}
}  // namespace

Wing::Wing(const WingDesign& design, const FlightCondition& flight, double frequency_hz,
           const SimulationSettings& settings)
    : design_(design),
      flap_(design.kinematics.flap, frequency_hz),
      sweep_(design.kinematics.sweep, frequency_hz),
      pitch_(design.kinematics.pitch, frequency_hz),
      twist_(design.kinematics.twist, frequency_hz),
      span_(design.geometry.span),
      mode_(settings.finite_span),
      tolerance_(settings.lifting_line_tolerance),
      max_iterations_(settings.lifting_line_max_iterations) {
  flight_speed_ = flight.speed;
  axis_angle_ = flight.axis_angle_deg * kDeg;
  root_ = {design.geometry.root_x, design.geometry.root_y, design.geometry.root_z};

  const int n = settings.elements;
  // Cosine strips cluster at the tip, and at the root too unless the wing continues into its
  // mirror image there (mirror mode with the root on the symmetry plane).
  const bool mirror = mode_ == FiniteSpanMode::kMirror;
  const double offset = mirror ? std::abs(design.geometry.root_y) : 0.0;
  const StripLayout layout = strip_layout(span_, n, settings.spacing == ElementSpacing::kCosine,
                                          !(mirror && offset == 0.0));
  const std::vector<double>& edges = layout.edges;
  std::vector<double> chords(n);
  double chord_sq = 0.0;
  const double inv_span = 1.0 / span_;
  for (int k = 0; k < n; ++k) {
    r_.push_back(layout.points[k]);
    r_over_span_.push_back(r_.back() * inv_span);
    dr_.push_back(edges[k + 1] - edges[k]);
    chords[k] = chord_at(design.geometry, r_.back() / span_);
    area_ += chords[k] * dr_.back();
    chord_sq += chords[k] * chords[k] * dr_.back();
  }
  mean_chord_ = chord_sq / area_;
  for (std::size_t k = 0; k < std::size(station_element_); ++k) {
    const auto nearest = std::min_element(r_over_span_.begin(), r_over_span_.end(), [&](double a, double b) {
      return std::abs(a - kAngleStations[k]) < std::abs(b - kAngleStations[k]);
    });
    station_element_[k] = static_cast<std::size_t>(nearest - r_over_span_.begin());
  }
  SectionParameters common;
  common.pitch_axis = design.geometry.pitch_axis;
  common.moment_axis = design.geometry.moment_axis;
  common.density = flight.density;
  common.polar = design_.airfoil.get();
  common.reynolds_set = design_.reynolds_set.get();
  common.viscosity = flight.viscosity;
  common.dynamic_stall = design_.dynamic_stall;
  common.dynamic_stall_set = design_.dynamic_stall_set;
  common.wagner = settings.wagner == WagnerModel::kJones ? kJonesWagner : kAccurateWagner;
  sections_ = SectionArray(chords, common);
  if (mode_ != FiniteSpanMode::kNone) {
    std::vector<double> eta(edges), points(r_);
    for (double& e : eta) e += offset;
    for (double& p : points) p += offset;
    // The unsteady wake's filaments grow at each edge's mean speed through the air.
    // (The cycle mean of sqrt(V_inf^2 + (r |de_s/dt|)^2) at the edge's r, exact for motion
    // perpendicular to the flight path; body motion not included.)
    std::vector<double> wake_speed;
    if (settings.trailing_wake == TrailingWakeModel::kUnsteady) {
      const std::vector<double> axis_rates = span_axis_rates(frequency_hz, 360);
      for (const double r : edges) {
        double sum = 0.0;
        for (const double rate : axis_rates) sum += std::sqrt(flight_speed_ * flight_speed_ + r * r * rate * rate);
        wake_speed.push_back(sum / static_cast<double>(axis_rates.size()));
      }
    }
    lifting_line_ = LiftingLine(eta, points, chords, mirror, wake_speed, common.wagner);
  }
  alpha_i_.assign(n, 0.0);
  speed_ratio_.assign(n, 1.0);
  theta_.assign(n, 0.0);
  cos_theta_.assign(n, 1.0);
  sin_theta_.assign(n, 0.0);
}

std::vector<double> Wing::span_axis_rates(double frequency_hz, int samples) const {
  std::vector<double> rates;
  for (int k = 0; k < samples; ++k) {
    const double t = k / (frequency_hz * samples);
    const MotionState b = flap_.evaluate(t), l = sweep_.evaluate(t);
    // |de_s/dt| = sqrt(betadot^2 + (Lambdadot cos beta)^2).
    rates.push_back(std::hypot(b.rate, l.rate * std::cos(b.value)));
  }
  return rates;
}

double Wing::mean_tip_speed(double frequency_hz, int samples) const {
  double sum = 0.0;
  for (const double rate : span_axis_rates(frequency_hz, samples)) sum += span_ * rate;
  return sum / samples;
}

Eigen::Vector3d Wing::force_per_span(std::size_t i) const {
  // The section force (f_c e_c + f_n e_n) with e_c, e_n the pitched frame (see the top).
  const SectionLoadArrays& l = sections_.loads();
  const double ct = cos_theta_[i], st = sin_theta_[i];
  return (l.f_c[i] * ct - l.f_n[i] * st) * e_c0_ + (l.f_c[i] * st + l.f_n[i] * ct) * e_n0_;
}

WingStep Wing::start(bool finite_span, const BodyState& body) {
  lifting_line_.reset();
  return evaluate(0.0, 0.0, true, finite_span, body);
}

WingStep Wing::advance(double t, double dt, bool finite_span, const BodyState& body) {
  return evaluate(t, dt, false, finite_span, body);
}

void Wing::set_section_inputs(const FrameProjections& f, const MotionState& pitch,
                              const MotionState& twist) {
  detail::run_vectorised([&]() FLAPIR_INLINE_BODY {
    const std::size_t n = sections_.size();
    const double* __restrict radius = r_.data();
    const double* __restrict x = r_over_span_.data();
    double* __restrict sin_theta = sin_theta_.data();
    double* __restrict cos_theta = cos_theta_.data();
    // Section pitch theta = pitch + (r/R) twist (eq. 3.3), its sine and cosine.
    double* __restrict theta = theta_.data();
#pragma omp simd
    for (std::size_t i = 0; i < n; ++i) theta[i] = pitch.value + x[i] * twist.value;
    detail::sincos_each(n, theta, sin_theta, cos_theta);

    SectionInputArrays& in = sections_.inputs();
    double* __restrict w_c = in.w_c.data();
    double* __restrict w_n = in.w_n.data();
    double* __restrict w_n_rate = in.w_n_rate.data();
    double* __restrict alpha_rate = in.alpha_rate.data();
    double* __restrict alpha_acc = in.alpha_acc.data();
#pragma omp simd
    for (std::size_t i = 0; i < n; ++i) {
      const double r = radius[i], st = sin_theta[i], ct = cos_theta[i];
      // e_c = ct e_c0 + st e_n0, e_n = ct e_n0 - st e_c0.
      const double w_c0 = f.air_c - r * f.rate_c, w_n0 = f.air_n - r * f.rate_n;
      const double theta_rate = pitch.rate + x[i] * twist.rate;
      const double wc = ct * w_c0 + st * w_n0;
      w_c[i] = wc;
      w_n[i] = ct * w_n0 - st * w_c0;
      // d(W . e_n)/dt = -r (d2e_s/dt2 . e_n) + W . (omega x e_n), omega = omega0 + thetadot e_s,
      // e_s x e_n = -e_c (thesis eq. 3.8 differentiated in the rotating section frame).
      const double w_dot_omega_x_en =
          ct * (f.air_xn - r * f.rate_xn) - st * (f.air_xc - r * f.rate_xc) - theta_rate * wc;
      w_n_rate[i] = (ct * f.air_acc_n - st * f.air_acc_c) - r * (ct * f.acc_n - st * f.acc_c) +
                    w_dot_omega_x_en;
      alpha_rate[i] = theta_rate + f.frame_rate;
      alpha_acc[i] = pitch.acceleration + x[i] * twist.acceleration + f.frame_acc;
    }
  });
}

WingStep Wing::evaluate(double t, double dt, bool first, bool finite_span, const BodyState& body) {
  const MotionState beta = flap_.evaluate(t), lam = sweep_.evaluate(t);
  const MotionState pitch = pitch_.evaluate(t), twist = twist_.evaluate(t);
  const double sb = std::sin(beta.value), cb = std::cos(beta.value);
  const double sl = std::sin(lam.value), cl = std::cos(lam.value);

  const Eigen::Vector3d e_s(cb * sl, cb * cl, -sb);
  const Eigen::Vector3d e_beta(-sb * sl, -sb * cl, -cb);  // d e_s / d beta = e_n0
  const Eigen::Vector3d e_lam(cb * cl, -cb * sl, 0.0);    // d e_s / d Lambda
  const Eigen::Vector3d e_bl(-sb * cl, sb * sl, 0.0);     // d2 e_s / d beta d Lambda
  const Eigen::Vector3d e_ll(-cb * sl, -cb * cl, 0.0);    // d2 e_s / d Lambda2
  const Eigen::Vector3d e_c0(cl, -sl, 0.0);
  const Eigen::Vector3d& e_n0 = e_beta;
  const Eigen::Vector3d span_rate = e_beta * beta.rate + e_lam * lam.rate;
  const Eigen::Vector3d span_acc =
      e_beta * beta.acceleration + e_lam * lam.acceleration - e_s * (beta.rate * beta.rate) +
      e_bl * (2.0 * beta.rate * lam.rate) + e_ll * (lam.rate * lam.rate);
  const Eigen::Vector3d omega0 = Eigen::Vector3d(0.0, 0.0, -lam.rate) - e_c0 * beta.rate;

  // The body's motion (see the top): air velocity at the root and the span axis's rate in the
  // flight-path frame, and their rates.
  const double phi = axis_angle_ + body.pitch.value, sp = std::sin(phi), cp = std::cos(phi);
  const double v = flight_speed_, h_rate = body.heave.rate, q = body.pitch.rate;
  const Eigen::Vector3d body_air(-v * cp - h_rate * sp, 0.0, -v * sp + h_rate * cp);
  const Eigen::Vector3d body_air_rate =
      q * Eigen::Vector3d(v * sp - h_rate * cp, 0.0, -v * cp - h_rate * sp) +
      body.heave.acceleration * Eigen::Vector3d(-sp, 0.0, cp);
  const Eigen::Vector3d omega_b(0.0, q, 0.0), omega_b_rate(0.0, body.pitch.acceleration, 0.0);
  const Eigen::Vector3d air = body_air - omega_b.cross(root_);
  const Eigen::Vector3d air_rate = body_air_rate - omega_b_rate.cross(root_);
  const Eigen::Vector3d span_motion = span_rate + omega_b.cross(e_s);
  const Eigen::Vector3d span_motion_rate =
      span_acc + omega_b_rate.cross(e_s) + omega_b.cross(span_rate);

  // Per-step projections on the unpitched frame (e_c0, e_n0): an element at radius r sees the
  // relative air velocity W = A - r S, so every dot product it needs is (projection of A) -
  // r (projection of S), and pitch theta rotates the pair.
  const Eigen::Vector3d x_c0 = omega0.cross(e_c0), x_n0 = omega0.cross(e_n0);
  FrameProjections f;
  f.air_c = air.dot(e_c0);
  f.rate_c = span_motion.dot(e_c0);
  f.air_n = air.dot(e_n0);
  f.rate_n = span_motion.dot(e_n0);
  f.air_xc = air.dot(x_c0);
  f.rate_xc = span_motion.dot(x_c0);
  f.air_xn = air.dot(x_n0);
  f.rate_xn = span_motion.dot(x_n0);
  f.air_acc_c = air_rate.dot(e_c0);
  f.air_acc_n = air_rate.dot(e_n0);
  f.acc_c = span_motion_rate.dot(e_c0);
  f.acc_n = span_motion_rate.dot(e_n0);
  // Section rotation about e_s from flap and sweep, omega0 . e_s = Lambdadot sin(beta), and from
  // the body's pitch, q e_s.y.
  f.frame_rate = lam.rate * sb + q * e_s.y();
  f.frame_acc = lam.acceleration * sb + lam.rate * beta.rate * cb +
                (body.pitch.acceleration * e_s.y() + q * span_rate.y());
  set_section_inputs(f, pitch, twist);
  const std::size_t n = sections_.size();
  const SectionInputArrays& in = sections_.inputs();
  if (first) {
    sections_.start();
  } else {
    sections_.advance(dt);
  }

  WingStep out;
  // The unsteady wake carries the circulation's history: it is solved at every step.
  const bool unsteady_wake = lifting_line_.unsteady_wake();
  if (unsteady_wake) {
    if (first) {
      lifting_line_.start_wake();
    } else {
      lifting_line_.advance_wake(dt, sections_.reduced_time_step());
    }
  }
  if ((finite_span || unsteady_wake) && mode_ != FiniteSpanMode::kNone) {
    out.lifting_line_iterations =
        lifting_line_.solve(sections_.speed(), sections_.alpha_unsteady(), theta_.data(), sections_,
                            tolerance_, max_iterations_, alpha_i_.data(), speed_ratio_.data());
    out.lifting_line_converged = lifting_line_.converged();
  } else {  // (speed_ratio_ stays 1: only the unsteady wake's line, solved every step, moves it)
    std::fill(alpha_i_.begin(), alpha_i_.end(), 0.0);
  }

  // Loads: sums over strips (midpoint rule on the lifting line's strips) of the force in the
  // unpitched frame, its first moment in r, and the pitching moments; then
  // F = S_c e_c0 + S_n e_n0, M = root x F + e_s x (R_c e_c0 + R_n e_n0) + (sum m) e_s,
  // P = -sum(f . v + m omega . e_s) (model.md §4), v = v_root + r S the element's velocity in the
  // flight-path frame: with body motion P includes the work of the heave and the body's pitch.
  out.out_of_range = sections_.compute_loads(alpha_i_.data(), speed_ratio_.data());
  if (design_.reynolds_set) {
    out.reynolds_outside = sections_.reynolds_outside();
    const auto [re_lo, re_hi] = std::minmax_element(sections_.reynolds(), sections_.reynolds() + n);
    out.reynolds_min = *re_lo;
    out.reynolds_max = *re_hi;
  }
  const SectionLoadArrays& loads = sections_.loads();
  const auto [lowest, highest] = std::minmax_element(loads.alpha_eff.begin(), loads.alpha_eff.end());
  out.alpha_eff_min_deg = *lowest / kDeg;
  out.alpha_eff_max_deg = *highest / kDeg;
  for (std::size_t k = 0; k < std::size(station_element_); ++k)
    out.alpha_eff_station_deg[k] = loads.alpha_eff[station_element_[k]] / kDeg;
  double s_c = 0.0, s_n = 0.0, r_c = 0.0, r_n = 0.0, m_sum = 0.0, m_power = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double ct = cos_theta_[i], st = sin_theta_[i], dr = dr_[i];
    const double f_c0 = (loads.f_c[i] * ct - loads.f_n[i] * st) * dr;
    const double f_n0 = (loads.f_c[i] * st + loads.f_n[i] * ct) * dr;
    s_c += f_c0;
    s_n += f_n0;
    r_c += r_[i] * f_c0;
    r_n += r_[i] * f_n0;
    const double m = loads.m_pitch_axis[i] * dr;
    m_sum += m;
    m_power += m * in.alpha_rate[i];
    out.axis_moment += loads.m_moment_axis[i] * dr;
  }
  e_c0_ = e_c0;
  e_n0_ = e_n0;
  out.force = s_c * e_c0 + s_n * e_n0;
  out.moment = root_.cross(out.force) + e_s.cross(r_c * e_c0 + r_n * e_n0) + m_sum * e_s;
  // v_root = (heave velocity) + omega_b x root, in body components (up is -z of the path frame).
  const Eigen::Vector3d root_velocity =
      Eigen::Vector3d(h_rate * sp, 0.0, -h_rate * cp) + omega_b.cross(root_);
  out.power = -(r_c * f.rate_c + r_n * f.rate_n) - m_power - out.force.dot(root_velocity);
  out.flap_deg = beta.value / kDeg;
  out.sweep_deg = lam.value / kDeg;
  out.pitch_root_deg = pitch.value / kDeg;
  out.pitch_tip_deg = (pitch.value + twist.value) / kDeg;
  out.flap_rate = beta.rate;
  out.tip = root_ + span_ * e_s;
  return out;
}

}  // namespace flapir
