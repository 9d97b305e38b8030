// Blade elements: apparent mass + Wagner-lagged circulatory loads (model.md §2).
//
// The element loops are written branch-free (selects, not ifs; detail::fast_math for the
// transcendental functions), marked `omp simd`, and run through detail::run_vectorised (AVX2
// when the processor has it); results do not depend on the variant.
#include "flapir/physics/unsteady_section.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <utility>

#include "flapir/physics/detail/fast_math.hpp"
#include "flapir/physics/wagner.hpp"
#include "vector_dispatch.hpp"

namespace flapir {

SectionArray::SectionArray(const std::vector<double>& chords, const SectionParameters& common)
    : common_(common), a_(2.0 * common.pitch_axis - 1.0), chord_(chords) {
  const std::size_t n = chords.size();
  for (const double c : chords) {
    b_.push_back(0.5 * c);
    two_over_chord_.push_back(2.0 / c);
  }
  // clang-format off
  for (std::vector<double>* v :
       {&in_.w_c, &in_.w_n, &in_.w_n_rate, &in_.alpha_rate, &in_.alpha_acc, &u_, &inv_u_,
        &alpha_n_, &q_eq_, &wagner_q_, &alpha_us_, &alpha_wake_,
        &u_last_, &delta_, &sin_delta_, &cos_delta_, &ds_, &cm_quarter_, &loads_.f_c, &loads_.f_n,
        &loads_.m_pitch_axis, &loads_.m_moment_axis, &loads_.cl, &loads_.cd,
        &loads_.cm_pitch_axis, &loads_.alpha_eff})
    v->assign(n, 0.0);
  // clang-format on
  for (std::vector<double>& x : wagner_x_) x.assign(n, 0.0);
  if (common.reynolds_set) {
    if (common.dynamic_stall && !common.dynamic_stall_set)
      throw std::logic_error("dynamic stall on a Reynolds-number set needs dynamic_stall_set");
    reynolds_.assign(n, 0.0);
    brackets_.assign(n);
  }
  if (common.reynolds_set && common.dynamic_stall_set) {
    stall_ = LeishmanBeddoesArray(n, common.dynamic_stall_set);
  } else if (common.dynamic_stall) {
    stall_ = LeishmanBeddoesArray(n, common.dynamic_stall);
  }
}

void SectionArray::update_kinematics(bool first) {
  detail::run_vectorised([&]() FLAPIR_INLINE_BODY {
    constexpr double kTwoPi = 2.0 * std::numbers::pi, kInvTwoPi = 1.0 / kTwoPi;
    const std::size_t n = size();
    const double* __restrict w_c = in_.w_c.data();
    const double* __restrict w_n = in_.w_n.data();
    const double* __restrict alpha_rate = in_.alpha_rate.data();
    const double* __restrict b = b_.data();
    double* __restrict u = u_.data();
    double* __restrict inv_u = inv_u_.data();
    double* __restrict alpha_n = alpha_n_.data();
    double* __restrict q_eq = q_eq_.data();
    const double a = a_;
#pragma omp simd
    for (std::size_t i = 0; i < n; ++i) {
      const double speed = std::sqrt(w_c[i] * w_c[i] + w_n[i] * w_n[i]);
      u[i] = speed;
      inv_u[i] = speed > kSpeedFloor ? 1.0 / speed : 0.0;
      // Unwrapped to the nearest 2 pi multiple of the last step's angle, so that reversed flow
      // does not make the wake input jump by 2 pi.
      const double raw = detail::atan2(w_n[i], -w_c[i]);
      const double turns = detail::round_to_integer((alpha_n[i] - raw) * kInvTwoPi);
      // (The first step has no last angle.)
      const double alpha = detail::select(first, raw, raw + turns * kTwoPi);
      alpha_n[i] = alpha;
      // Three-quarter-chord input on U alpha_eq (eqs. 3.14-3.15): q = U alpha_n + b (1/2 - a)
      // alphadot.
      q_eq[i] = speed * alpha + b[i] * (0.5 - a) * alpha_rate[i];
    }
  });
  if (const ReynoldsPolarSet* set = common_.reynolds_set) {
    // (A scalar loop: the bracket's logarithm; paid only by sets.)
    const double re_per_speed_chord = common_.density / common_.viscosity;
    reynolds_outside_ = 0;
    for (std::size_t i = 0; i < size(); ++i) {
      const double re = re_per_speed_chord * u_[i] * chord_[i];
      const ReynoldsBracket br = set->bracket(re);
      reynolds_[i] = re;
      brackets_.set(i, br);
      reynolds_outside_ += br.outside ? 1 : 0;
    }
    if (stall_.enabled()) stall_.set_reynolds(brackets_);
  }
}

// alpha_unsteady and the wake-induced angle from q_eff; below kSpeedFloor the angle is the
// geometric one and the wake induces nothing (every circulatory load vanishes with U^2).
namespace {
inline void set_angles(double q_eff, double q_eq, double u, double inv_u, double alpha_n,
                       double& alpha_us, double& alpha_wake) {
  const bool moving = u > kSpeedFloor;
  alpha_us = moving ? q_eff * inv_u : alpha_n;
  alpha_wake = moving ? (q_eq - q_eff) * inv_u : 0.0;
}
}  // namespace

void SectionArray::start() {
  update_kinematics(true);
  const std::size_t n = size();
  std::fill(ds_.begin(), ds_.end(), 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    WagnerState w;
    w.start(common_.wagner, q_eq_[i]);
    for (int j = 0; j < kMaxWagnerTerms; ++j) wagner_x_[j][i] = w.x[j];
    wagner_q_[i] = w.q_last;
    set_angles(w.effective(), q_eq_[i], u_[i], inv_u_[i], alpha_n_[i], alpha_us_[i],
               alpha_wake_[i]);
  }
  if (stall_.enabled()) stall_.start();
}

void SectionArray::advance(double dt) {
  const std::size_t n = size();
  std::swap(u_last_, u_);  // the last speeds; update_kinematics overwrites all of u_
  update_kinematics(false);
  detail::run_vectorised([&]() FLAPIR_INLINE_BODY {
    const double* __restrict two_over_chord = two_over_chord_.data();
    const double* __restrict u = u_.data();
    const double* __restrict inv_u = inv_u_.data();
    const double* __restrict alpha_n = alpha_n_.data();
    const double* __restrict q_eq = q_eq_.data();
    const double* __restrict u_last = u_last_.data();
    static_assert(kMaxWagnerTerms == 4);
    double* __restrict x0 = wagner_x_[0].data();
    double* __restrict x1 = wagner_x_[1].data();
    double* __restrict x2 = wagner_x_[2].data();
    double* __restrict x3 = wagner_x_[3].data();
    double* __restrict wq = wagner_q_.data();
    const WagnerFunction wagner = common_.wagner;
    double* __restrict alpha_us = alpha_us_.data();
    double* __restrict alpha_wake = alpha_wake_.data();
    double* __restrict ds_out = ds_.data();
#pragma omp simd
    for (std::size_t i = 0; i < n; ++i) {
      // Reduced time s = (2/c) int U dt, trapezoidal (eq. 3.11).
      const double ds = 0.5 * (u_last[i] + u[i]) * dt * two_over_chord[i];
      ds_out[i] = ds;
      WagnerState w{{x0[i], x1[i], x2[i], x3[i]}, wq[i]};
      const double q_eff = w.advance(wagner, q_eq[i], ds);
      x0[i] = w.x[0];
      x1[i] = w.x[1];
      x2[i] = w.x[2];
      x3[i] = w.x[3];
      wq[i] = w.q_last;
      set_angles(q_eff, q_eq[i], u[i], inv_u[i], alpha_n[i], alpha_us[i], alpha_wake[i]);
    }
  });
  if (stall_.enabled()) stall_.begin_step(ds_.data());
}

void SectionArray::lift_all(std::size_t n, const double* alpha_eff, double* cl,
                            double* slope) const {
  if (stall_.enabled()) {
    stall_.lift_all(alpha_eff, cl, slope);
  } else if (common_.reynolds_set) {
    detail::run_vectorised([&]() FLAPIR_INLINE_BODY {
      const PolarTable set = common_.reynolds_set->table();
      const double* __restrict a_min = brackets_.alpha_min.data();
      const double* __restrict a_max = brackets_.alpha_max.data();
      const int* __restrict lo = brackets_.lo.data();
      const int* __restrict hi = brackets_.hi.data();
      const double* __restrict w = brackets_.w.data();
#pragma omp simd
      for (std::size_t i = 0; i < n; ++i) {
        const PolarPoint pp = BracketTable{set, lo[i], hi[i], w[i], a_min[i], a_max[i]}.lookup(alpha_eff[i]);
        cl[i] = pp.cl;
        slope[i] = pp.cl_slope;
      }
    });
  } else {
    PolarLiftCurves(*common_.polar).lift_all(n, alpha_eff, cl, slope);
  }
}

int SectionArray::compute_loads(const double* alpha_induced, const double* speed_ratio) {
  const std::size_t n = size();
  // Effective angles, then the circulatory coefficients there: from the static polar, or
  // from dynamic stall (which also records the step's states).
  for (std::size_t i = 0; i < n; ++i) loads_.alpha_eff[i] = alpha_us_[i] - alpha_induced[i];
  const int out_of_range =
      stall_.enabled()
          ? stall_.update(loads_.alpha_eff.data(), loads_.cl.data(), loads_.cd.data(),
                          cm_quarter_.data())
      : common_.reynolds_set
          ? detail::run_vectorised([&]() FLAPIR_INLINE_BODY {
              const PolarTable set = common_.reynolds_set->table();
              const double* __restrict a_min = brackets_.alpha_min.data();
              const double* __restrict a_max = brackets_.alpha_max.data();
              const int* __restrict lo = brackets_.lo.data();
              const int* __restrict hi = brackets_.hi.data();
              const double* __restrict w = brackets_.w.data();
              const double* __restrict alpha_eff = loads_.alpha_eff.data();
              double* __restrict cl = loads_.cl.data();
              double* __restrict cd = loads_.cd.data();
              double* __restrict cm = cm_quarter_.data();
              int outside = 0;
#pragma omp simd reduction(+ : outside)
              for (std::size_t i = 0; i < n; ++i) {
                const PolarPoint pp =
                    BracketTable{set, lo[i], hi[i], w[i], a_min[i], a_max[i]}.lookup(alpha_eff[i]);
                cl[i] = pp.cl;
                cd[i] = pp.cd;
                cm[i] = pp.cm;
                outside += pp.out_of_range ? 1 : 0;
              }
              return outside;
            })
          : detail::run_vectorised([&]() FLAPIR_INLINE_BODY {
              const PolarTable polar = common_.polar->table();
              const double* __restrict alpha_eff = loads_.alpha_eff.data();
              double* __restrict cl = loads_.cl.data();
              double* __restrict cd = loads_.cd.data();
              double* __restrict cm = cm_quarter_.data();
              int outside = 0;
#pragma omp simd reduction(+ : outside)
              for (std::size_t i = 0; i < n; ++i) {
                const PolarPoint pp = polar.lookup(alpha_eff[i]);
                cl[i] = pp.cl;
                cd[i] = pp.cd;
                cm[i] = pp.cm;
                outside += pp.out_of_range ? 1 : 0;
              }
              return outside;
            });

  detail::run_vectorised([&]() FLAPIR_INLINE_BODY {
    const double rho = common_.density, a = a_, x_p = common_.pitch_axis;
    const double arm = common_.moment_axis - common_.pitch_axis;
    const double* __restrict alpha_i = alpha_induced;
    const double* __restrict alpha_wake = alpha_wake_.data();
    double* __restrict sin_delta = sin_delta_.data();
    double* __restrict cos_delta = cos_delta_.data();
    // Rotation of the relative wind by the wake- and span-induced angles delta.
    double* __restrict delta = delta_.data();
#pragma omp simd
    for (std::size_t i = 0; i < n; ++i) delta[i] = alpha_wake[i] + alpha_i[i];
    detail::sincos_each(n, delta, sin_delta, cos_delta);

    const double* __restrict chord = chord_.data();
    const double* __restrict b_arr = b_.data();
    const double* __restrict u_arr = u_.data();
    const double* __restrict inv_u = inv_u_.data();
    const double* __restrict w_c = in_.w_c.data();
    const double* __restrict w_n = in_.w_n.data();
    const double* __restrict w_n_rate = in_.w_n_rate.data();
    const double* __restrict alpha_rate = in_.alpha_rate.data();
    const double* __restrict alpha_acc = in_.alpha_acc.data();
    const double* __restrict cl_in = loads_.cl.data();
    const double* __restrict cd_in = loads_.cd.data();
    const double* __restrict cm_in = cm_quarter_.data();
    const double* __restrict ratio = speed_ratio;
    double* __restrict f_c = loads_.f_c.data();
    double* __restrict f_n = loads_.f_n.data();
    double* __restrict m_pa = loads_.m_pitch_axis.data();
    double* __restrict m_ma = loads_.m_moment_axis.data();
    double* __restrict cm_out = loads_.cm_pitch_axis.data();
#pragma omp simd
    for (std::size_t i = 0; i < n; ++i) {
      const double c = chord[i], b = b_arr[i], u = u_arr[i];
      // The circulatory loads' dynamic pressure, on the effective wind's speed ratio[i] u.
      const double u_eff = u * ratio[i];
      const double q = 0.5 * rho * u_eff * u_eff;

      // Circulatory lift and drag (eqs. 3.39-3.41) on the effective relative wind: the relative
      // wind rotated by the wake- and span-induced angles delta.
      // alpha_dir = alpha_n - delta: rotate the known direction of the relative wind by delta.
      const double cos_n = u > kSpeedFloor ? -w_c[i] * inv_u[i] : 1.0;
      const double sin_n = w_n[i] * inv_u[i];
      const double sd = sin_n * cos_delta[i] - cos_n * sin_delta[i];
      const double cd = cos_n * cos_delta[i] + sin_n * sin_delta[i];
      const double lift_c = q * c * cl_in[i], drag = q * c * cd_in[i];

      // Apparent mass (eqs. 3.9-3.10, BAH 5-311/5-312 non-circulatory part), with
      // hddot + d(U alpha)/dt = d(w_n)/dt for a time-varying incident speed (eq. 3.17).
      const double k_am = std::numbers::pi * rho * b * b;
      const double l_nc = k_am * (w_n_rate[i] - b * a * alpha_acc[i]);
      const double m_nc = k_am * (b * a * w_n_rate[i] - 0.5 * u * b * alpha_rate[i] -
                                  b * b * (0.125 + a * a) * alpha_acc[i]);

      // Table c_m is about the quarter chord: transfer to the pitch axis with the circulatory
      // normal-force coefficient on the same effective wind (model.md §2).
      const double cm_pa = cm_in[i] + (x_p - 0.25) * (cl_in[i] * cd + cd_in[i] * sd);

      f_c[i] = lift_c * sd - drag * cd;
      const double normal = lift_c * cd + drag * sd + l_nc;
      f_n[i] = normal;
      const double moment = q * c * c * cm_pa + m_nc;
      m_pa[i] = moment;
      // Moment about the reference axis: M_ref = M_pa + (x_ref - x_p) c (e_c x f) . e_s.
      m_ma[i] = moment + arm * c * normal;
      cm_out[i] = cm_pa;
    }
  });
  return out_of_range;
}

UnsteadySection::UnsteadySection(const SectionParameters& params)
    : params_(params), elements_({params.chord}, params) {}

void UnsteadySection::set_input(const SectionInput& in) {
  SectionInputArrays& arrays = elements_.inputs();
  arrays.w_c[0] = in.w_c;
  arrays.w_n[0] = in.w_n;
  arrays.w_n_rate[0] = in.w_n_rate;
  arrays.alpha_rate[0] = in.alpha_rate;
  arrays.alpha_acc[0] = in.alpha_acc;
}

void UnsteadySection::start(const SectionInput& in) {
  set_input(in);
  elements_.start();
}

void UnsteadySection::advance(const SectionInput& in, double dt) {
  set_input(in);
  elements_.advance(dt);
}

SectionLoads UnsteadySection::loads(double alpha_induced) {
  SectionLoads out;
  const double speed_ratio = 1.0;
  out.out_of_range = elements_.compute_loads(&alpha_induced, &speed_ratio) > 0;
  const SectionLoadArrays& l = elements_.loads();
  out.f_c = l.f_c[0];
  out.f_n = l.f_n[0];
  out.m_pitch_axis = l.m_pitch_axis[0];
  out.m_moment_axis = l.m_moment_axis[0];
  out.cl = l.cl[0];
  out.cd = l.cd[0];
  out.cm_pitch_axis = l.cm_pitch_axis[0];
  out.alpha_eff = l.alpha_eff[0];
  return out;
}

}  // namespace flapir
