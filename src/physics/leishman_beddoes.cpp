// Leishman–Beddoes dynamic stall (see the header for the variant and its equations).
#include "flapir/physics/leishman_beddoes.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>

#include "flapir/physics/detail/fast_math.hpp"
#include "vector_dispatch.hpp"


// The fields of detail::LeishmanBeddoesState, for code that handles each of them alike.
#define FLAPIR_LB_FIELDS(X)                                                              \
  X(cn_pot) X(d_p) X(f_p) X(d_f) X(alpha_f) X(d_alpha_f) X(c_v) X(cn_v) X(tau_v) X(f_pp) \
  X(le_separated) X(separating) X(loading) X(d_cn_pot) X(vortex_weight) X(excursion)     \
  X(le_weight) X(d_f_pp)

namespace flapir {

namespace {
constexpr double kDeg = std::numbers::pi / 180.0;
// Rows this close to alpha0 take f interpolated linearly between the nearest rows outside
// (the inversion divides by alpha - alpha0: there a 0.1 deg error in alpha0 moves the ratio
// by 5 %, and a ragged table's f would jump between 0 and 1 from row to row).
constexpr double kNearZeroLift = 2.0 * kDeg;
// The attached-flow line is fitted over windows this wide inside +-kAttachedRange; a table
// zero crossing within kOnLine of its intercept is taken as alpha0. Where a polar has no c_l
// extreme, the stall angles are where f falls to 0.7 beyond its highest value within
// kSlopeWindow of alpha0.
constexpr double kLineWindow = 6.0 * kDeg;
constexpr double kAttachedRange = 30.0 * kDeg;
constexpr double kOnLine = 1.0 * kDeg;
constexpr double kSlopeWindow = 10.0 * kDeg;
// A c_l extreme is the static stall if nothing within this much beyond it exceeds it.
constexpr double kStallClearance = 3.0 * kDeg;
// f at alpha1 and alpha2 (OpenFAST's definition).
constexpr double kStallSeparation = 0.7;
// Width of the blend to the static table beyond UACutout.
constexpr double kCutoutBlend = 5.0 * kDeg;
// A vortex reaches its full weight once C_n' has gone this far (as attached normal force:
// C_nalpha x this angle) beyond the critical Cn1 or Cn2 (see "Continuity" in the header).
constexpr double kOnsetBand = 1.0 * kDeg;
// Vortex lift of the sign opposite to its source's is gone from the carried state once the
// source has grown this far past 0 (as C_nalpha x this angle; see "Continuity").
constexpr double kSignBand = 1.0 * kDeg;

struct Entry {
  const char* name;
  double LeishmanBeddoesParameters::*field;
  bool angle;  // given in degrees in design files
};
// clang-format off
constexpr Entry kEntries[] = {
    {"alpha0", &LeishmanBeddoesParameters::alpha0, true},
    {"alpha1", &LeishmanBeddoesParameters::alpha1, true},
    {"alpha2", &LeishmanBeddoesParameters::alpha2, true},
    {"C_nalpha", &LeishmanBeddoesParameters::C_nalpha, false},
    {"Cn1", &LeishmanBeddoesParameters::Cn1, false},
    {"Cn2", &LeishmanBeddoesParameters::Cn2, false},
    {"T_f0", &LeishmanBeddoesParameters::T_f0, false},
    {"T_V0", &LeishmanBeddoesParameters::T_V0, false},
    {"T_p", &LeishmanBeddoesParameters::T_p, false},
    {"T_VL", &LeishmanBeddoesParameters::T_VL, false},
    {"St_sh", &LeishmanBeddoesParameters::St_sh, false},
    {"x_cp_bar", &LeishmanBeddoesParameters::x_cp_bar, false},
    {"eta_e", &LeishmanBeddoesParameters::eta_e, false},
    {"Cd0", &LeishmanBeddoesParameters::Cd0, false},
    {"Cm0", &LeishmanBeddoesParameters::Cm0, false},
    {"UACutout", &LeishmanBeddoesParameters::UACutout, true},
};
// clang-format on

// OpenFAST parameters that have no counterpart here, with the reason.
std::string unused_reason(const std::string& name) {
  for (const char* n : {"A1", "A2", "b1", "b2", "A5", "b5"})
    if (name == n)
      return "the attached-flow indicial response is the section's Wagner function (model.md "
             "§2), the same for every airfoil; it is not set here";
  for (const char* n : {"S1", "S2", "S3", "S4", "k0", "k1", "k2", "k3", "k1_hat"})
    if (name == n)
      return "an exponential-fit constant of OpenFAST's UAMod 1; here f and the moment come from "
             "the static table itself";
  if (name == "filtCutOff") return "FlapIR's angles are analytic, not filtered measurements";
  return "";
}

std::string degrees(double rad) {
  std::ostringstream s;
  s << rad / kDeg << " deg";
  return s.str();
}

FLAPIR_ALWAYS_INLINE double square(double x) { return x * x; }
// x limited to [0, 1]. (Selects, not std::clamp, and ordered comparisons: GCC vectorises the
// element loop then.)
FLAPIR_ALWAYS_INLINE double unit_interval(double x) { return x < 0.0 ? 0.0 : (x > 1.0 ? 1.0 : x); }
// The fraction of a step of length ds during which a clock starting at `start` stays below
// `limit`: 1 for a step of length 0 that starts below it.
FLAPIR_ALWAYS_INLINE double fraction_below(double limit, double start, double ds) {
  return ds > 0.0 ? unit_interval((limit - start) / ds) : (start < limit ? 1.0 : 0.0);
}
// The part of the step from x0 to x1 on the far side of `level` (x1 past it, x0 not): the
// fraction of the step after x crossed it, on a straight line between the two.
FLAPIR_ALWAYS_INLINE double fraction_after(double level, double x0, double x1) {
  return unit_interval((x1 - level) / (x1 - x0));
}

// The part of a step during which a straight line in time, from g0 at its start to g1 at its
// end, is positive: the interval [lo, hi] of [0, 1] (empty: lo = hi).
struct StepInterval {
  double lo, hi;
};
FLAPIR_ALWAYS_INLINE StepInterval positive_part(double g0, double g1) {
  const double cross = g0 / (g0 - g1);  // where it changes sign (used only if it does)
  return {g0 > 0.0 ? 0.0 : (g1 > 0.0 ? cross : 1.0), g0 > 0.0 ? (g1 > 0.0 ? 1.0 : cross) : 1.0};
}
FLAPIR_ALWAYS_INLINE double overlap(const StepInterval& a, const StepInterval& b) {
  const double lo = a.lo > b.lo ? a.lo : b.lo, hi = a.hi < b.hi ? a.hi : b.hi;
  return hi > lo ? hi - lo : 0.0;
}

// The fraction of a step during which a quantity changed with the sign of a direction, which
// goes in a straight line from `direction0` at the step's start to `direction1` at its end:
// the quantity's rate, taken as the step before's increment at that step's middle and this
// step's at this one's, is a straight line in time too. (The attached load grows in magnitude:
// the direction is C_n^pot, whose sign may change within the step; f'' falls: direction -1.)
// Continuous in all four arguments.
FLAPIR_ALWAYS_INLINE double share_moving(double last_rise, double rise, double direction0,
                                          double direction1) {
  const double r0 = 0.5 * (last_rise + rise), r1 = 1.5 * rise - 0.5 * last_rise;
  return overlap(positive_part(r0, r1), positive_part(direction0, direction1)) +
         overlap(positive_part(-r0, -r1), positive_part(-direction0, -direction1));
}

// The separation lag's half-step factor sqrt(exp(-ds sigma / T_f0)) for a step from a state
// with leading-edge share `le_weight` and share `separating` of f'' falling, given the step's
// exponent -ds / (2 T_f0): T_f = T_f0 / sigma, sigma = 1 + w_le (1.5 w_sep - 0.5), which is 2,
// 1/2 and 1 where the shares are whole (see "Continuity" in the header). It holds for the
// whole step: computed once per step, not per trial.
FLAPIR_ALWAYS_INLINE double separation_lag_factor(double le_weight, double separating,
                                                 double f_exponent) {
  return detail::exp((1.0 + le_weight * (1.5 * separating - 0.5)) * f_exponent);
}
// A vortex's strength, its share of a full vortex: 0 to 1 as C_n' has gone from 0 to
// C_nalpha x kOnsetBand past the critical value (`excursion`, its farthest; see "Continuity").
FLAPIR_ALWAYS_INLINE double vortex_strength(const LeishmanBeddoesParameters& p, double excursion) {
  return unit_interval(excursion / (p.C_nalpha * kOnsetBand));
}

// The share of a step during which a leading edge separated at its start (C_n' = `last`,
// beyond Cn1 or Cn2) stays separated, C_n' going on a straight line to `now`: 1 if it is still
// beyond at the end (or C_n' did not change).
FLAPIR_ALWAYS_INLINE double share_before_reattached(const LeishmanBeddoesParameters& p,
                                                    double last, double now) {
  const double after = now == last ? 0.0
                                   : (last > p.Cn1 ? fraction_after(-p.Cn1, -last, -now)
                                                   : fraction_after(p.Cn2, last, now));
  return 1.0 - after;
}

// The share of a step in which the vortex source's changes feed C_n^v, from the held state
// alone (so that it is computed once per step and the trial c_l does not depend on it): all
// of it but the exception of [3] eq. 1.52 (the vortex past the trailing edge while the attached
// load grows), as fractions of the step (see "Continuity"): the load's share of growth times
// the part of the step with the clock (tau_v, 0 without a vortex) past T_VL and the vortex not
// yet gone, times the vortex's strength. Its end is the later of the clock passing 2 T_VL and
// the leading edge (if separated) reattaching on C_n' extrapolated by the last increment of
// C_n^pot.
FLAPIR_ALWAYS_INLINE double feed_share(const LeishmanBeddoesParameters& p,
                                       const detail::LeishmanBeddoesState& h, double ds) {
  const double tau_v = h.tau_v, cn_prime = h.cn_pot - h.d_p;
  const bool le_sep = h.le_separated > 0.5, has_clock = tau_v > 0.0;
  const double before_end = fraction_below(2.0 * p.T_VL, tau_v, ds);
  const double predicted_reattached =
      le_sep ? share_before_reattached(p, cn_prime, cn_prime + h.d_cn_pot) : 0.0;
  const double predicted_end =
      before_end > predicted_reattached ? before_end : predicted_reattached;
  const bool clock_ends = has_clock & (tau_v + ds > 2.0 * p.T_VL);
  const double tracked = clock_ends ? predicted_end : 1.0;
  const double past_edge = tracked - fraction_below(p.T_VL, tau_v, ds);
  return 1.0 - h.loading * vortex_strength(p, h.excursion) * (past_edge > 0.0 ? past_edge : 0.0);
}

// What a step takes from the held state alone, once per step (held for the lifting line's
// trials): the separation lag's half-step factor for the step's exponent -ds / (2 T_f0), and
// the vortex feed's share.
struct HeldFactors {
  double e_f, feed;
};
FLAPIR_ALWAYS_INLINE HeldFactors held_factors(const LeishmanBeddoesParameters& p,
                                              const detail::LeishmanBeddoesState& h,
                                              double f_exponent, double ds) {
  return {separation_lag_factor(h.le_weight, h.separating, f_exponent), feed_share(p, h, ds)};
}

// Kirchhoff's factor K(f) = ((1 + sqrt f) / 2)^2 (LB eq. 19).
double kirchhoff(double f) { return square(0.5 * (1.0 + std::sqrt(f))); }

// The vortex's travel |tau_v| / T_VL: 1 at the trailing edge, held at 2, a chord downstream,
// where its moment has faded ([3] eq. 1.57) and beyond which its chordwise force stays. (A
// negative clock is that of a vortex gone in the last step at -tau_v, whose share of that step
// still acts, at its final travel.)
FLAPIR_ALWAYS_INLINE double vortex_travel(double tau_v, double t_vl) {
  const double travel = (tau_v < 0.0 ? -tau_v : tau_v) / t_vl;
  return travel < 2.0 ? travel : 2.0;  // (not std::min, which keeps the element loop scalar)
}

// Static normal force of a table row at angle a (rad), with Cd0 removed from the drag ([3]
// eqs. 1.2: C_l = C_n cos a + C_c sin a, C_d = C_n sin a - C_c cos a + Cd0).
double normal_force(double a, double cl, double cd, double cd0) {
  return cl * std::cos(a) + (cd - cd0) * std::sin(a);
}
// The attached-flow lift line: the least-squares line through the rows of the steepest
// window of kLineWindow (at least 3 rows) inside +-30 deg; slope (1/rad) and zero-lift angle.
struct LiftLine {
  bool valid = false;
  double slope = 0.0, zero = 0.0;
};
LiftLine steepest_lift_line(const PolarTable& t, int rows) {
  LiftLine best;
  for (int i = 0; i < rows; ++i) {
    double n = 0.0, sa = 0.0, sc = 0.0, saa = 0.0, sac = 0.0;
    for (int j = 0; j < rows; ++j) {
      if (std::abs(t.alpha[j] - t.alpha[i]) > 0.5 * kLineWindow || std::abs(t.alpha[j]) > kAttachedRange)
        continue;
      n += 1.0;
      sa += t.alpha[j];
      sc += t.cl[j];
      saa += t.alpha[j] * t.alpha[j];
      sac += t.alpha[j] * t.cl[j];
    }
    const double var = saa - sa * sa / n;
    if (n < 3.0 || !(var > 0.0)) continue;
    const double slope = (sac - sa * sc / n) / var;
    if (!best.valid || slope > best.slope) {
      best.valid = true;
      best.slope = slope;
      best.zero = sa / n - (sc / n) / slope;
    }
  }
  return best;
}

// The row where a walk from alpha0 in direction dir (+1, -1) starts: the first row at or
// above alpha0, or the last row below it (-1 or rows when there is none).
int first_row(const PolarTable& t, int rows, double alpha0, int dir) {
  int i = 0;
  while (i < rows && t.alpha[i] < alpha0) ++i;
  return dir > 0 ? i : i - 1;
}

// Static separation point from Kirchhoff's relation inverted ([3] eq. 1.33), on the polar's
// rows; 0 beyond the first row (going out from alpha0) where it reaches 0.
std::vector<double> separation_points(const PolarTable& t, int rows, double alpha0, double c_na,
                                      double cd0) {
  std::vector<double> f(rows, 1.0);
  int below = -1, above = rows;  // the nearest rows outside the band around alpha0
  for (int i = 0; i < rows; ++i) {
    const double d = t.alpha[i] - alpha0;
    if (std::abs(d) < kNearZeroLift) continue;
    if (d < 0.0) below = i;
    if (d > 0.0 && above == rows) above = i;
    const double ratio = normal_force(t.alpha[i], t.cl[i], t.cd[i], cd0) / (c_na * d);
    f[i] = ratio <= 0.25 ? 0.0 : std::min(1.0, square(2.0 * std::sqrt(ratio) - 1.0));
  }
  if (below >= 0 && above < rows) {  // (a band at the table's end keeps f = 1)
    for (int i = below + 1; i < above; ++i) {
      const double w = (t.alpha[i] - t.alpha[below]) / (t.alpha[above] - t.alpha[below]);
      f[i] = f[below] + w * (f[above] - f[below]);
    }
  }
  for (int i = first_row(t, rows, alpha0, +1), seen = 0; i < rows; ++i)
    seen = seen || f[i] == 0.0, f[i] *= !seen;
  for (int i = first_row(t, rows, alpha0, -1), seen = 0; i >= 0; --i)
    seen = seen || f[i] == 0.0, f[i] *= !seen;
  return f;
}

// The static stall going from alpha0 in direction `dir`: the first c_l extreme (maximum above,
// minimum below) that no row within kStallClearance beyond it exceeds; NaN if none inside the
// table (its last row does not count).
double stall_angle(const PolarTable& t, int rows, double alpha0, int dir) {
  for (int i = first_row(t, rows, alpha0, dir); i >= 0 && i < rows; i += dir) {
    int k = i + dir;
    bool beaten = false, beyond = false;
    for (; k >= 0 && k < rows; k += dir) {
      if (dir * (t.alpha[k] - t.alpha[i]) > kStallClearance) {
        beyond = true;
        break;
      }
      beaten = beaten || dir * (t.cl[k] - t.cl[i]) >= 0.0;
    }
    if (!beaten && beyond) return t.alpha[i];
  }
  return std::nan("");
}

// The first angle, going from alpha0 in direction `dir` (+1, -1), where f falls to `level`
// after its highest value within kSlopeWindow (measured tables can dip near alpha0, where
// c_l is small and noisy); that value's angle if it is already at or below `level`; NaN if f
// does not fall to `level` inside the table.
double separation_angle(const PolarTable& t, int rows, const std::vector<double>& f, double alpha0,
                        int dir, double level) {
  int top = -1;
  for (int k = first_row(t, rows, alpha0, dir); k >= 0 && k < rows && dir * (t.alpha[k] - alpha0) <= kSlopeWindow; k += dir)
    if (top < 0 || f[k] > f[top]) top = k;
  if (top < 0) return std::nan("");
  if (f[top] <= level) return t.alpha[top];  // separated to `level` from alpha0 on
  for (int k = top + dir; k >= 0 && k < rows; k += dir) {
    if (f[k] <= level) {
      const int j = k - dir;
      return t.alpha[j] + (level - f[j]) / (f[k] - f[j]) * (t.alpha[k] - t.alpha[j]);
    }
  }
  return std::nan("");
}
}  // namespace

const std::vector<std::string>& leishman_beddoes_parameter_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    for (const Entry& e : kEntries) n.push_back(e.name);
    return n;
  }();
  return names;
}

LeishmanBeddoesAirfoil::LeishmanBeddoesAirfoil(std::shared_ptr<const AirfoilPolar> polar,
                                               std::vector<ParameterOverride> overrides)
    : polar_(std::move(polar)), overrides_(std::move(overrides)),
      separation_("separation", {{0.0, 1.0, 0.0, 0.0}, {1.0, 1.0, 0.0, 0.0}}) {
  const AirfoilPolar& polar_ref = *polar_;
  const PolarTable t = polar_ref.table();
  const int rows = static_cast<int>(polar_ref.size());
  const double lo = polar_ref.alpha_min_rad(), hi = polar_ref.alpha_max_rad();
  const std::string& table = polar_ref.name();

  // Overrides first (by name; angles to rad), so that derived values use them.
  auto given = [&](const char* name) { return !derived(name); };
  for (const ParameterOverride& o : overrides_) {
    const Entry* entry = nullptr;
    for (const Entry& e : kEntries)
      if (o.name == e.name) entry = &e;
    if (entry == nullptr) {
      const std::string reason = unused_reason(o.name);
      if (!reason.empty()) throw DynamicStallError(o.name, "not used: " + reason);
      std::string list;
      for (const std::string& n : leishman_beddoes_parameter_names()) list += " " + n;
      throw DynamicStallError(o.name, "unknown dynamic-stall parameter; expected one of:" + list);
    }
    if (!std::isfinite(o.value)) throw DynamicStallError(o.name, "must be a finite number");
    p_.*(entry->field) = entry->angle ? o.value * kDeg : o.value;
  }

  const LiftLine line = steepest_lift_line(t, rows);
  if (!given("alpha0")) {
    // The table's own zero crossing where it lies on the attached-flow line (within 1 deg of
    // its intercept: exact for symmetric sections); else the line's intercept (low-Reynolds
    // polars can cross zero far out, on a laminar-separation plateau).
    const double crossing = polar_ref.zero_lift_alpha();
    p_.alpha0 = line.valid && !(std::abs(crossing - line.zero) < kOnLine) ? line.zero : crossing;
    if (!std::isfinite(p_.alpha0))
      throw DynamicStallError("alpha0", "the polar " + table +
                                            " has no angle of zero lift (c_l never rises through "
                                            "0): supply alpha0");
  }
  if (!(p_.alpha0 > lo && p_.alpha0 < hi))
    throw DynamicStallError("alpha0", "must lie inside the polar's range " + degrees(lo) +
                                          " .. " + degrees(hi));
  const PolarPoint at_zero = polar_ref.lookup(p_.alpha0);
  if (!given("Cd0")) p_.Cd0 = at_zero.cd;
  if (!given("Cm0")) p_.Cm0 = at_zero.cm;

  if (!given("C_nalpha")) {
    if (!line.valid)
      throw DynamicStallError("C_nalpha", "the polar " + table +
                                              " has no 3 points within 6 deg inside +-30 deg to "
                                              "fit the attached-flow slope on: supply C_nalpha");
    p_.C_nalpha = line.slope;
  }
  if (!(p_.C_nalpha > 0.0)) throw DynamicStallError("C_nalpha", "must be > 0 (1/rad)");

  const std::vector<double> f = separation_points(t, rows, p_.alpha0, p_.C_nalpha, p_.Cd0);
  std::vector<PolarRow> curve;
  for (int i = 0; i < rows; ++i) curve.push_back({t.alpha[i] / kDeg, f[i], 0.0, 0.0});
  separation_ = AirfoilPolar(table + " (separation curve)", curve);
  // The element loop locates an angle once for both tables: they must share their rows.
  if (separation_.size() != polar_->size())
    throw std::logic_error("separation curve of " + table + ": rows differ from the polar's");

  const char* stall_hint =
      ": supply alpha1, alpha2, Cn1 and Cn2, or set dynamic_stall: none (the polar then applies "
      "as it is)";
  for (const int dir : {+1, -1}) {
    const char* angle_name = dir > 0 ? "alpha1" : "alpha2";
    double LeishmanBeddoesParameters::*angle =
        dir > 0 ? &LeishmanBeddoesParameters::alpha1 : &LeishmanBeddoesParameters::alpha2;
    if (!given(angle_name)) {
      // The static stall (OpenFAST: "approximately the stall angle"), else where f falls to 0.7.
      p_.*angle = stall_angle(t, rows, p_.alpha0, dir);
      if (!std::isfinite(p_.*angle))
        p_.*angle = separation_angle(t, rows, f, p_.alpha0, dir, kStallSeparation);
      if (!std::isfinite(p_.*angle))
        throw DynamicStallError(angle_name, "the polar " + table + " has no stall " +
                                                (dir > 0 ? "above" : "below") +
                                                " alpha0 inside its range (no c_l extreme, and "
                                                "the separation point never falls to 0.7)" +
                                                stall_hint);
    }
    const double a = p_.*angle;
    if (!(dir * (a - p_.alpha0) > 0.0 && a >= lo && a <= hi))
      throw DynamicStallError(angle_name, std::string("must lie ") +
                                              (dir > 0 ? "above" : "below") + " alpha0 (" +
                                              degrees(p_.alpha0) + ") inside the polar's range " +
                                              degrees(lo) + " .. " + degrees(hi));
    const char* cn_name = dir > 0 ? "Cn1" : "Cn2";
    double LeishmanBeddoesParameters::*cn =
        dir > 0 ? &LeishmanBeddoesParameters::Cn1 : &LeishmanBeddoesParameters::Cn2;
    if (!given(cn_name)) {
      // The static normal force at the stall angle; where it has the wrong sign (a cambered
      // low-Reynolds section separated below alpha0 at positive lift), Kirchhoff's at f = 0.7.
      const PolarPoint at_stall = polar_ref.lookup(a);
      const double cn_static = normal_force(a, at_stall.cl, at_stall.cd, p_.Cd0);
      p_.*cn = dir * cn_static > 0.0 ? cn_static
                                     : p_.C_nalpha * (a - p_.alpha0) * kirchhoff(kStallSeparation);
    }
  }
  if (!(p_.Cn1 > 0.0)) throw DynamicStallError("Cn1", "must be > 0");
  if (!(p_.Cn2 < 0.0)) throw DynamicStallError("Cn2", "must be < 0");
  for (const char* name : {"T_f0", "T_V0", "T_p", "T_VL", "St_sh"}) {
    for (const Entry& e : kEntries)
      if (name == std::string(e.name) && !(p_.*(e.field) > 0.0))
        throw DynamicStallError(name, "must be > 0");
  }
  if (!(p_.x_cp_bar >= 0.0 && p_.x_cp_bar <= 1.0))
    throw DynamicStallError("x_cp_bar", "must be in [0, 1] (a fraction of the chord)");
  if (!(p_.eta_e >= 0.0 && p_.eta_e <= 1.0)) throw DynamicStallError("eta_e", "must be in [0, 1]");
  if (!(p_.Cd0 >= 0.0)) throw DynamicStallError("Cd0", "must be >= 0");
  if (!(p_.UACutout > 0.0 && p_.UACutout <= std::numbers::pi))
    throw DynamicStallError("UACutout", "must be in (0, 180] deg");
}

bool LeishmanBeddoesAirfoil::derived(const std::string& name) const {
  return std::none_of(overrides_.begin(), overrides_.end(),
                      [&](const ParameterOverride& o) { return o.name == name; });
}

LeishmanBeddoesSet::LeishmanBeddoesSet(std::shared_ptr<const ReynoldsPolarSet> polars,
                                       std::vector<ParameterOverride> overrides)
    : polars_(std::move(polars)) {
  std::vector<std::shared_ptr<const AirfoilPolar>> curves;
  for (const ReynoldsPolar& m : polars_->members()) {
    try {
      members_.push_back(std::make_shared<const LeishmanBeddoesAirfoil>(m.polar, overrides));
    } catch (const DynamicStallError& e) {
      std::ostringstream os;
      os << "the set's polar at Re " << m.reynolds << ": " << e.what();
      throw DynamicStallError(e.key(), os.str());
    }
    curves.push_back(resample(members_.back()->separation(), polars_->grid_deg()));
  }
  separation_ = StackedPolars(std::move(curves));
}

void LeishmanBeddoesArray::ElementParameters::assign(std::size_t n) {
#define FLAPIR_LB_ADDRESS(f) &f,
  for (std::vector<double>* v : {FLAPIR_LB_INTERPOLATED(FLAPIR_LB_ADDRESS)}) v->assign(n, 0.0);
#undef FLAPIR_LB_ADDRESS
}

void LeishmanBeddoesArray::States::assign(std::size_t n) {
#define FLAPIR_LB_ADDRESS(f) &f,
  for (std::vector<double>* v : {FLAPIR_LB_FIELDS(FLAPIR_LB_ADDRESS)}) v->assign(n, 0.0);
#undef FLAPIR_LB_ADDRESS
}

LeishmanBeddoesArray::LeishmanBeddoesArray(std::size_t n,
                                           std::shared_ptr<const LeishmanBeddoesAirfoil> airfoil)
    : n_(n), airfoil_(std::move(airfoil)), polar_table_(airfoil_->polar().table()),
      separation_table_(airfoil_->separation().table()) {
  held_.assign(n);
  next_.assign(n);
  for (std::vector<double>* v : {&ds_, &e_p_, &e_f_, &e_v_, &f_exponent_, &feed_}) v->assign(n, 0.0);
}

LeishmanBeddoesArray::LeishmanBeddoesArray(std::size_t n, std::shared_ptr<const LeishmanBeddoesSet> set)
    : n_(n), set_(std::move(set)), polar_table_(set_->polars().table()),
      separation_table_(set_->separation_table()) {
  held_.assign(n);
  next_.assign(n);
  for (std::vector<double>* v : {&ds_, &e_p_, &e_f_, &e_v_, &f_exponent_, &feed_}) v->assign(n, 0.0);
  element_.assign(n);
}

void LeishmanBeddoesArray::set_reynolds(const ReynoldsBrackets& brackets) {
  brackets_ = &brackets;
  const int rows = set_->polars().rows();
  ElementParameters& e = element_;
  for (std::size_t i = 0; i < n_; ++i) {
    const auto& a = set_->member(static_cast<std::size_t>(brackets.lo[i] / rows))->parameters();
    const auto& b = set_->member(static_cast<std::size_t>(brackets.hi[i] / rows))->parameters();
    const double w = brackets.w[i];
#define FLAPIR_LB_BLEND(f) e.f[i] = a.f + w * (b.f - a.f);
    FLAPIR_LB_INTERPOLATED(FLAPIR_LB_BLEND)
#undef FLAPIR_LB_BLEND
  }
}

LeishmanBeddoesParameters LeishmanBeddoesArray::parameters(std::size_t i) const {
  if (!set_) return airfoil_->parameters();
  LeishmanBeddoesParameters p;
#define FLAPIR_LB_READ(f) p.f = element_.f[i];
  FLAPIR_LB_INTERPOLATED(FLAPIR_LB_READ)
#undef FLAPIR_LB_READ
  return p;
}

BracketTable LeishmanBeddoesArray::static_table(std::size_t i) const {
  return brackets_->table(polar_table_, i);
}

BracketTable LeishmanBeddoesArray::separation_table(std::size_t i) const {
  return brackets_->table(separation_table_, i);
}

void LeishmanBeddoesArray::start() {
  first_ = true;
  updated_ = false;
  std::fill(ds_.begin(), ds_.end(), 0.0);
  std::fill(e_p_.begin(), e_p_.end(), 1.0);
  std::fill(f_exponent_.begin(), f_exponent_.end(), 0.0);
  std::fill(e_f_.begin(), e_f_.end(), 1.0);
  std::fill(e_v_.begin(), e_v_.end(), 1.0);
  std::fill(feed_.begin(), feed_.end(), 1.0);
}

namespace {
// One element's states (one step's worth) and its step.
// The flags of a state are the step's flow regime, decided at its end and used by the next
// step, as OpenFAST's UnsteadyAero does ("other states"): within a step the coefficients are
// then a continuous function of the angle, which the lifting line's Newton iteration needs.
using ElementState = detail::LeishmanBeddoesState;
struct ElementStep {
  PolarPoint out;
  ElementState next;
};

// The step of one element to circulatory angle `alpha` from the held state `h`, with the
// step's reduced-time increment ds and half-step decay factors sqrt(exp(-ds/T)) eh_p, eh_f
// (T_f of the held state: separation_lag_factor) and eh_v (see the header for the equations).
// kTrial: only c_l and its slope dc_l/dalpha (the lifting line's trial evaluations; the
// states are not needed), else c_l, c_d, c_m and the states.
// (Table: PolarTable for one polar, BracketTable on a Reynolds-number set.)
template <bool kTrial, class Table>
FLAPIR_ALWAYS_INLINE ElementStep element_step(const LeishmanBeddoesParameters& p,
                                              const Table& polar,
                                              const Table& separation,
                                              const ElementState& h, double alpha, double ds,
                                              double eh_p, double eh_f, double eh_v,
                                              double fed) {
  ElementStep s;
  ElementState& n = s.next;
  // The regime of the last step: leading edge separated (C_n' beyond Cn1 or Cn2), trailing-edge
  // separation growing (f'' falling), attached load rising in magnitude.
  const bool le_sep = h.le_separated > 0.5, separating = h.separating > 0.5;
  const bool loading = h.loading > 0.5;

  // 1. Pressure lag (LB eqs. 15-17).
  n.cn_pot = p.C_nalpha * (alpha - p.alpha0);
  n.d_p = h.d_p * eh_p * eh_p + (n.cn_pot - h.cn_pot) * eh_p;
  const double cn_prime = n.cn_pot - n.d_p;
  n.alpha_f = cn_prime / p.C_nalpha + p.alpha0;

  // 2. Trailing-edge separation (LB eqs. 18-21), T_f = T_f0 / sigma: sigma = 2 separating with
  // the leading edge separated, 1/2 reattaching with it separated, else 1 (see the header).
  const PolarPoint sep_f = separation.lookup(n.alpha_f);  // f' and df'/dalpha_f
  n.f_p = sep_f.cl;
  // (With the step's shares of both conditions: separation_lag_factor.)
  const double ehf = eh_f;
  const double ef = ehf * ehf;
  n.d_f = h.d_f * ef + (n.f_p - h.f_p) * ehf;
  const double f_raw = n.f_p - n.d_f;
  n.f_pp = f_raw < 0.0 ? 0.0 : (f_raw > 1.0 ? 1.0 : f_raw);  // (no std::clamp: it returns a
                                                           // reference, which keeps the loop scalar)

  // The departure from steady flow at alpha: normal and chordwise force of f'' against those
  // of f_static(alpha) (LB eqs. 19-20 less their steady values), so that the static table is
  // reproduced exactly when f'' = f_static.
  // f_static and its slope, and below the static table at alpha: one location serves both
  // (the separation curve has the polar's rows).
  const auto at_alpha = polar.locate(alpha);
  const PolarPoint sep = separation.at(at_alpha);
  const double root_dyn = std::sqrt(n.f_pp), root_st = std::sqrt(sep.cl);
  const double k_dyn = square(0.5 * (1.0 + root_dyn)), k_st = square(0.5 * (1.0 + root_st));
  // (sincos_reduced: |alpha| < 1e5 rad for any physical angle, unwrapped or not.)
  const detail::SinCos trig = detail::sincos_reduced(alpha);
  const double sin_a = trig.sin, cos_a = trig.cos;
  const double d_cn_f = n.cn_pot * (k_dyn - k_st);
  const double d_cc = p.eta_e * n.cn_pot * sin_a * (root_dyn - root_st);

  // The vortex clock. A vortex born within this step (C_n' past Cn1 or Cn2 at its end, not at
  // its start) starts at the crossing, the fraction theta of the step before the end. (The
  // conditions use & and |, not && and ||: without short-circuit branches GCC vectorises the
  // element loop.)
  const double cn_prime_last = h.cn_pot - h.d_p;
  const bool le_sep_now = (cn_prime > p.Cn1) | (cn_prime < p.Cn2);
  const bool has_clock = h.tau_v > 0.0;
  const bool onset = !has_clock & !le_sep & le_sep_now;
  const double theta = cn_prime > p.Cn1 ? fraction_after(p.Cn1, cn_prime_last, cn_prime)
                                        : fraction_after(-p.Cn2, -cn_prime_last, -cn_prime);
  // A leading edge separating again while a vortex is tracked: the tracked vortex goes on in
  // proportion to its strength (its share of a full vortex, from its excursion) and to the
  // share of the step before its clock passes 2 T_VL, and the new separation's clock and share
  // of the step take the rest, so that a vortex left by a tiny excursion, or one at the end of
  // its life, does not hold the clock of the next one (see "Continuity").
  const bool again = has_clock & !le_sep & le_sep_now;
  const double before_end = fraction_below(2.0 * p.T_VL, h.tau_v, ds);
  const double carried = vortex_strength(p, h.excursion) * before_end;
  const double clock_on = has_clock ? h.tau_v + ds : (le_sep ? ds : (onset ? theta * ds : 0.0));
  const double running = again ? carried * clock_on + (1.0 - carried) * theta * ds : clock_on;
  // The vortex has gone after twice its travel time with the leading edge reattached, at
  // `lasted`, the fraction of the step before that (the later of the clock passing 2 T_VL and
  // C_n' coming back within Cn1 and Cn2); it still acts in the next step for that fraction.
  const bool gone = !le_sep_now & (running > 2.0 * p.T_VL);
  const double before_reattached =
      le_sep ? share_before_reattached(p, cn_prime_last, cn_prime) : 0.0;
  const double lasted = before_end > before_reattached ? before_end : before_reattached;

  // 3. Leading-edge vortex (LB eqs. 22-24, [3] eqs. 1.47-1.53): the vortex source's changes
  // feed C_n^v, except once the vortex has passed the trailing edge while the attached load
  // still grows (then it only decays), and it acts while a vortex is tracked (tau_v > 0).
  // C_n^v does not carry into the next step with the sign opposite to its source's (OpenFAST
  // clips it at 0); here it fades out as the opposite source grows from 0 to C_nalpha x
  // kSignBand, since a clip at once jumps when the source passes 0 with C_n^pot (alpha_E
  // crossing alpha0, see "Continuity"). The step's own output is not clipped, so that c_l stays
  // smooth in the trial angle (a clip there stalled the lifting line on 4 of the default
  // design's 240 steps).
  n.c_v = n.cn_pot * (1.0 - k_dyn);
  // (The share of the step fed, `fed`: feed_share, once per step.)
  const double cn_v = h.cn_v * (eh_v * eh_v) + fed * (n.c_v - h.c_v) * eh_v;
  const double source_along = cn_v < 0.0 ? -n.c_v : n.c_v;  // < 0: the opposite sign
  n.cn_v = cn_v * unit_interval(1.0 + source_along / (p.C_nalpha * kSignBand));
  const double vortex = h.vortex_weight * cn_v;
  // Its chordwise force ([3] eq. 1.55, Minnema-Pierce: tan(alpha_e) ~ alpha_e), which turns
  // negative once the vortex is past the trailing edge, held a chord downstream (unbounded, a
  // vortex tracked long after it left the chord made c_l so uneven in the trial angle that the
  // lifting line stalled on 441 instead of 113 of the Fejtek & Nehera sweep's 2520 steps).
  const double vortex_reach = 1.0 - vortex_travel(h.tau_v, p.T_VL);
  const double d_cc_v = vortex * (alpha - p.alpha0) * vortex_reach;

  const double d_cn = d_cn_f + vortex;
  const PolarPoint st = polar.at(at_alpha);
  const double cl = st.cl + d_cn * cos_a + (d_cc + d_cc_v) * sin_a;  // [3] eqs. 1.2
  // Beyond UACutout: blend to the static table.
  const double turns = detail::round_to_integer((alpha - p.alpha0) * (0.5 / std::numbers::pi));
  const double off = std::abs(alpha - p.alpha0 - 2.0 * std::numbers::pi * turns);
  const double blend = (off - p.UACutout) / kCutoutBlend;
  const double w = blend < 0.0 ? 0.0 : (blend > 1.0 ? 1.0 : blend);
  s.out.cl = cl + w * (st.cl - cl);
  s.out.out_of_range = st.out_of_range;
  if constexpr (kTrial) {
    // dc_l/dalpha with the held states: through alpha_f (weight 1 - eh_p), f' and f''
    // (weight 1 - ehf, 0 where f'' is clipped), Kirchhoff's factor and the vortex feed.
    const double df_pp =
        f_raw > 0.0 && f_raw < 1.0 ? sep_f.cl_slope * (1.0 - eh_p) * (1.0 - ehf) : 0.0;
    const double dk_dyn = root_dyn > 0.0 ? 0.25 * (1.0 + root_dyn) / root_dyn * df_pp : 0.0;
    const double dk_st = root_st > 0.0 ? 0.25 * (1.0 + root_st) / root_st * sep.cl_slope : 0.0;
    const double dvortex =
        h.vortex_weight * fed * (p.C_nalpha * (1.0 - k_dyn) - n.cn_pot * dk_dyn) * eh_v;
    const double dd_cn = p.C_nalpha * (k_dyn - k_st) + n.cn_pot * (dk_dyn - dk_st) + dvortex;
    const double droot_dyn = root_dyn > 0.0 ? 0.5 * df_pp / root_dyn : 0.0;
    const double droot_st = root_st > 0.0 ? 0.5 * sep.cl_slope / root_st : 0.0;
    const double dd_cc = p.eta_e * ((p.C_nalpha * sin_a + n.cn_pot * cos_a) * (root_dyn - root_st) +
                                    n.cn_pot * sin_a * (droot_dyn - droot_st)) +
                         (dvortex * (alpha - p.alpha0) + vortex) * vortex_reach;
    const double slope = st.cl_slope + dd_cn * cos_a - d_cn * sin_a + dd_cc * sin_a +
                         (d_cc + d_cc_v) * cos_a;
    s.out.cl_slope = slope + w * (st.cl_slope - slope);
    return s;
  }

  // The separation angle of the moment lags with 0.1 T_f ([3] eq. 1.43): its half-step
  // factor is ehf^10.
  const double eh2 = ehf * ehf, eh5 = eh2 * eh2 * ehf, ehm = eh5 * eh5;
  n.d_alpha_f = h.d_alpha_f * (ehm * ehm) + (n.alpha_f - h.alpha_f) * ehm;
  const double alpha_ff = n.alpha_f - n.d_alpha_f;
  const double t_sh = 2.0 * (1.0 - h.f_pp) / p.St_sh;
  // A new vortex while the attached load still grows (a vortex is not born on the way down).
  const bool reborn = le_sep & separating & loading & (running >= p.T_VL + t_sh);
  // (A vortex gone keeps its clock, negated, for its share in the next step: see
  // vortex_travel.)
  const double tau = gone ? -running : (reborn ? 0.0 : running);
  n.tau_v = tau;
  // The vortex's weight in the next step: its share of time (theta after its birth, `lasted`
  // after it has gone, else 1 while it lives), times its strength, which grows with the
  // farthest C_n' has gone past the critical value in its life, to 1 at kOnsetBand.
  const double time_weight =
      gone ? lasted
           : (onset ? theta
                    : (again ? carried + (1.0 - carried) * theta
                             : (running > 0.0 ? 1.0 : 0.0)));
  const double beyond =
      cn_prime > p.Cn1 ? cn_prime - p.Cn1 : (cn_prime < p.Cn2 ? p.Cn2 - cn_prime : 0.0);
  const double peak = h.excursion > beyond ? h.excursion : beyond;
  const double lives_on = gone ? 0.0 : time_weight;  // (not `(time_weight > 0) & !gone`,
                                                      // which keeps the loop scalar)
  n.excursion = lives_on > 0.0 ? peak : 0.0;
  n.vortex_weight = time_weight * vortex_strength(p, peak);
  n.d_cn_pot = n.cn_pot - h.cn_pot;
  // The vortex's centre of pressure reaches the trailing edge at tau_v = T_VL; its moment
  // then fades as [3] eq. 1.57 has it, to 0 a chord downstream.
  const double cm_v = -p.x_cp_bar *
                      (1.0 - detail::sincos_reduced(std::numbers::pi * vortex_travel(tau, p.T_VL)).cos) *
                      vortex;
  const double cm = polar.lookup(alpha_ff).cm + cm_v;
  const double cd = st.cd + d_cn * sin_a - (d_cc + d_cc_v) * cos_a;
  s.out.cd = cd + w * (st.cd - cd);
  s.out.cm = cm + w * (st.cm - cm);

  n.le_separated = le_sep_now ? 1.0 : 0.0;
  // f'' falling ([3] "TESF") and the leading edge separated, as shares of the step: f''s rate a
  // line through its last two increments; the leading edge from its crossing within the step.
  n.separating = share_moving(h.d_f_pp, n.f_pp - h.f_pp, -1.0, -1.0);
  n.d_f_pp = n.f_pp - h.f_pp;
  n.le_weight = le_sep_now ? (le_sep ? 1.0 : theta) : (le_sep ? before_reattached : 0.0);
  n.loading = share_moving(h.d_cn_pot, n.cn_pot - h.cn_pot, h.cn_pot, n.cn_pot);
  return s;
}

// The steady state of an element at angle alpha: no lag, no vortex.
template <class Table>
ElementState steady_state(const LeishmanBeddoesParameters& p, const Table& separation,
                          double alpha) {
  ElementState s{};
  s.cn_pot = p.C_nalpha * (alpha - p.alpha0);
  s.alpha_f = alpha;
  s.f_p = s.f_pp = separation.lookup(alpha).cl;
  s.c_v = s.cn_pot * (1.0 - kirchhoff(s.f_pp));
  s.le_separated = s.cn_pot > p.Cn1 || s.cn_pot < p.Cn2 ? 1.0 : 0.0;
  s.le_weight = s.le_separated;
  return s;
}
}  // namespace

detail::LeishmanBeddoesState LeishmanBeddoesArray::held(std::size_t i) const {
#define FLAPIR_LB_LOAD(f) held_.f[i],
  return {FLAPIR_LB_FIELDS(FLAPIR_LB_LOAD)};
#undef FLAPIR_LB_LOAD
}

void LeishmanBeddoesArray::hold_steady(const double* alpha_e) {
  for (std::size_t i = 0; i < n_; ++i) {
    const ElementState s = set_ ? steady_state(parameters(i), separation_table(i), alpha_e[i])
                                : steady_state(airfoil_->parameters(), separation_table_, alpha_e[i]);
#define FLAPIR_LB_STORE(f) held_.f[i] = s.f;
    FLAPIR_LB_FIELDS(FLAPIR_LB_STORE)
#undef FLAPIR_LB_STORE
    const HeldFactors f = held_factors(parameters(i), s, f_exponent_[i], ds_[i]);
    e_f_[i] = f.e_f;
    feed_[i] = f.feed;
  }
}

PolarPoint LeishmanBeddoesArray::coefficients_at(std::size_t i, double alpha_e) const {
  if (first_) {
    // The first step holds the steady state at the trial angle itself (no lag, no vortex), so
    // c_l and its slope are the static table's there.
    const PolarPoint st = set_ ? static_table(i).lookup(alpha_e) : polar_table_.lookup(alpha_e);
    return {.cl = st.cl, .cl_slope = st.cl_slope, .out_of_range = st.out_of_range};
  }
  const ElementState h = held(i);
  const LeishmanBeddoesParameters p = parameters(i);
  if (set_)
    return element_step<true>(p, static_table(i), separation_table(i), h, alpha_e, ds_[i], e_p_[i],
                              e_f_[i], e_v_[i], feed_[i])
        .out;
  return element_step<true>(p, polar_table_, separation_table_, h, alpha_e, ds_[i], e_p_[i],
                            e_f_[i], e_v_[i], feed_[i])
      .out;
}

namespace {
// Element i's step in the element loop, on one polar's parameters and tables for every element,
// or on a Reynolds-number set with each element's interpolated parameters and its bracket of
// the stacked tables. (Each builds its tables inside the call: GCC does not vectorise a loop
// that copies the table structures.)
struct OnePolar {
  LeishmanBeddoesParameters p;
  PolarTable polar, separation;
  FLAPIR_ALWAYS_INLINE const LeishmanBeddoesParameters& parameters(std::size_t) const { return p; }
  template <bool kTrial>
  FLAPIR_ALWAYS_INLINE ElementStep step(std::size_t, const ElementState& h, double alpha,
                                        double ds, double eh_p, double eh_f, double eh_v,
                                        double fed) const {
    return element_step<kTrial>(p, polar, separation, h, alpha, ds, eh_p, eh_f, eh_v, fed);
  }
};

struct OnReynoldsSet {
  PolarTable polar, separation;
#define FLAPIR_LB_POINTER(f) const double* __restrict f;
  FLAPIR_LB_INTERPOLATED(FLAPIR_LB_POINTER)
#undef FLAPIR_LB_POINTER
  const double *__restrict w, *__restrict alpha_min, *__restrict alpha_max;
  const int *__restrict lo, *__restrict hi;
  FLAPIR_ALWAYS_INLINE LeishmanBeddoesParameters parameters(std::size_t i) const {
    LeishmanBeddoesParameters p;
#define FLAPIR_LB_READ(f) p.f = f[i];
    FLAPIR_LB_INTERPOLATED(FLAPIR_LB_READ)
#undef FLAPIR_LB_READ
    return p;
  }
  template <bool kTrial>
  FLAPIR_ALWAYS_INLINE ElementStep step(std::size_t i, const ElementState& h, double alpha,
                                        double ds, double eh_p, double eh_f, double eh_v,
                                        double fed) const {
    const LeishmanBeddoesParameters p = parameters(i);
    const BracketTable at_polar{polar, lo[i], hi[i], w[i], alpha_min[i], alpha_max[i]};
    const BracketTable at_separation{separation, lo[i], hi[i], w[i], alpha_min[i], alpha_max[i]};
    return element_step<kTrial>(p, at_polar, at_separation, h, alpha, ds, eh_p, eh_f, eh_v,
                                fed);
  }
};
}  // namespace

// The element loop of lift_all (kTrial: c_l and slope) and of update (c_l, c_d, c_m, and the
// next states into `next`), element i stepped by airfoil.step (OnePolar, OnReynoldsSet). Every array goes through a
// restrict pointer, so that GCC vectorises the loop without run-time alias checks. Returns how
// many angles left the polar.
template <bool kTrial, class Airfoil>
FLAPIR_ALWAYS_INLINE int LeishmanBeddoesArray::element_loop(const Airfoil& airfoil,
                                                           const double* alpha_e, double* cl,
                                                           double* slope, double* cd, double* cm,
                                                           States* next) const {
  const std::size_t n = n_;
#define FLAPIR_LB_POINTERS(f)                      \
  const double* __restrict h_##f = held_.f.data(); \
  [[maybe_unused]] double* __restrict x_##f = kTrial ? nullptr : next->f.data();
  FLAPIR_LB_FIELDS(FLAPIR_LB_POINTERS)
#undef FLAPIR_LB_POINTERS
  const double* __restrict alpha = alpha_e;
  const double* __restrict step = ds_.data();
  const double* __restrict e_p = e_p_.data();
  const double* __restrict e_f = e_f_.data();
  const double* __restrict e_v = e_v_.data();
  const double* __restrict feed = feed_.data();
  double* __restrict cl_out = cl;
  [[maybe_unused]] double* __restrict slope_out = slope;
  [[maybe_unused]] double* __restrict cd_out = cd;
  [[maybe_unused]] double* __restrict cm_out = cm;
  int outside = 0;
#pragma omp simd reduction(+ : outside)
  for (std::size_t i = 0; i < n; ++i) {
#define FLAPIR_LB_LOAD(f) h_##f[i],
    const ElementState held{FLAPIR_LB_FIELDS(FLAPIR_LB_LOAD)};
#undef FLAPIR_LB_LOAD
    const ElementStep s =
        airfoil.template step<kTrial>(i, held, alpha[i], step[i], e_p[i], e_f[i], e_v[i],
                                      feed[i]);
    cl_out[i] = s.out.cl;
    outside += s.out.out_of_range ? 1 : 0;
    if constexpr (kTrial) {
      slope_out[i] = s.out.cl_slope;
    } else {
      cd_out[i] = s.out.cd;
      cm_out[i] = s.out.cm;
#define FLAPIR_LB_STORE(f) x_##f[i] = s.next.f;
      FLAPIR_LB_FIELDS(FLAPIR_LB_STORE)
#undef FLAPIR_LB_STORE
    }
  }
  return outside;
}

template <class Body>
auto LeishmanBeddoesArray::on_airfoil(const Body& body) const {
  // (One vectorised body per case: with both loops in one body GCC vectorised the one-polar
  // loop poorly, 23 us against 14 us per 50-element step.)
  if (!set_) {
    return detail::run_vectorised([&]() FLAPIR_INLINE_BODY {
      const OnePolar airfoil{airfoil_->parameters(), polar_table_, separation_table_};
      return body(airfoil);
    });
  }
  return detail::run_vectorised([&]() FLAPIR_INLINE_BODY {
    const ReynoldsBrackets& b = *brackets_;
#define FLAPIR_LB_DATA(f) element_.f.data(),
    const OnReynoldsSet airfoil{polar_table_, separation_table_,
                                FLAPIR_LB_INTERPOLATED(FLAPIR_LB_DATA) b.w.data(),
                                b.alpha_min.data(), b.alpha_max.data(), b.lo.data(), b.hi.data()};
#undef FLAPIR_LB_DATA
    return body(airfoil);
  });
}

void LeishmanBeddoesArray::begin_step(const double* ds) {
  if (updated_) {
    std::swap(held_, next_);
    first_ = false;
  }
  updated_ = false;
  // The step's factors per element, from its parameters and its held state.
  on_airfoil([&](const auto& airfoil) FLAPIR_INLINE_BODY {
    const std::size_t n = n_;
    double* __restrict step = ds_.data();
    double* __restrict e_p = e_p_.data();
    double* __restrict f_exponent = f_exponent_.data();
    double* __restrict e_f = e_f_.data();
    double* __restrict e_v = e_v_.data();
    double* __restrict feed = feed_.data();
#define FLAPIR_LB_POINTERS(f) const double* __restrict h_##f = held_.f.data();
    FLAPIR_LB_FIELDS(FLAPIR_LB_POINTERS)
#undef FLAPIR_LB_POINTERS
#pragma omp simd
    for (std::size_t i = 0; i < n; ++i) {
      const LeishmanBeddoesParameters& p = airfoil.parameters(i);
      step[i] = ds[i];
      e_p[i] = detail::exp(-0.5 / p.T_p * ds[i]);
      f_exponent[i] = -0.5 / p.T_f0 * ds[i];
      e_v[i] = detail::exp(-0.5 / p.T_V0 * ds[i]);
#define FLAPIR_LB_LOAD(f) h_##f[i],
      const detail::LeishmanBeddoesState h{FLAPIR_LB_FIELDS(FLAPIR_LB_LOAD)};
#undef FLAPIR_LB_LOAD
      const HeldFactors factors = held_factors(p, h, f_exponent[i], ds[i]);
      e_f[i] = factors.e_f;
      feed[i] = factors.feed;
    }
  });
}

template <bool kTrial>
int LeishmanBeddoesArray::step_elements(const double* alpha_e, double* cl, double* slope,
                                        double* cd, double* cm, States* next) const {
  return on_airfoil([&](const auto& airfoil) FLAPIR_INLINE_BODY {
    return element_loop<kTrial>(airfoil, alpha_e, cl, slope, cd, cm, next);
  });
}

void LeishmanBeddoesArray::lift_all(const double* alpha_e, double* cl, double* slope) const {
  if (first_) {  // the first step holds the steady state of each trial angle: the static table
    for (std::size_t i = 0; i < n_; ++i) {
      const PolarPoint out = coefficients_at(i, alpha_e[i]);
      cl[i] = out.cl;
      slope[i] = out.cl_slope;
    }
    return;
  }
  step_elements<true>(alpha_e, cl, slope, nullptr, nullptr, nullptr);
}

int LeishmanBeddoesArray::update(const double* alpha_e, double* cl, double* cd, double* cm) {
  if (first_) hold_steady(alpha_e);  // the first step starts from the steady state
  const int out_of_range = step_elements<false>(alpha_e, cl, nullptr, cd, cm, &next_);
  updated_ = true;
  return out_of_range;
}

}  // namespace flapir
