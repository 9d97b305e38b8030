// FlappingMAV: the time loop, mirror-wing totals, averages and coefficients (model.md §4).
#include "flapir/physics/flapping_mav.hpp"

#include <algorithm>
#include <chrono>
#include <iterator>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "flapir/physics/cycle_extremes.hpp"
#include "flapir/physics/trailing_wake.hpp"

namespace flapir {

Loads& Loads::operator+=(const Loads& o) {
  fx += o.fx; fy += o.fy; fz += o.fz;
  mx += o.mx; my += o.my; mz += o.mz;
  lift += o.lift; thrust += o.thrust; power += o.power;
  return *this;
}

Loads& Loads::operator*=(double s) {
  fx *= s; fy *= s; fz *= s;
  mx *= s; my *= s; mz *= s;
  lift *= s; thrust *= s; power *= s;
  return *this;
}

namespace {
constexpr double kDeg = std::numbers::pi / 180.0;

// Lift (perpendicular to the flight path, up) and thrust (along it) of a body-axes force
// (x forward, z down) when the flapping axis is inclined by gamma nose-up (eqs. 3.43-3.44); with
// body pitch, by gamma + theta_b(t).
struct FlightPath {
  explicit FlightPath(double gamma) : sin_g(std::sin(gamma)), cos_g(std::cos(gamma)) {}
  double lift(double fx, double fz) const { return fx * sin_g - fz * cos_g; }
  double thrust(double fx, double fz) const { return fx * cos_g + fz * sin_g; }
  double sin_g, cos_g;
};

// Loads of a wing and its mirror image, with lift and thrust.
Loads pair_loads(const WingStep& w, const FlightPath& path) {
  Loads l;
  l.fx = 2.0 * w.force.x();
  l.fy = 0.0;
  l.fz = 2.0 * w.force.z();
  l.mx = 0.0;
  l.my = 2.0 * w.moment.y();
  l.mz = 0.0;
  l.power = 2.0 * w.power;
  l.lift = path.lift(l.fx, l.fz);
  l.thrust = path.thrust(l.fx, l.fz);
  return l;
}

bool all_finite(const Loads& l) {
  return std::isfinite(l.fx) && std::isfinite(l.fy) && std::isfinite(l.fz) &&
         std::isfinite(l.mx) && std::isfinite(l.my) && std::isfinite(l.mz) &&
         std::isfinite(l.power);
}

constexpr const char* kLeadingColumns[] = {"time_s", "phase", "body_heave_m", "body_pitch_deg"};
constexpr const char* kWingColumns[] = {
    "flap_deg", "flap_rate_deg_s", "sweep_deg", "pitch_root_deg", "pitch_tip_deg", "tip_x_m",
    "tip_y_m", "tip_z_m", "Fx_N", "Fz_N", "My_Nm", "lift_N", "thrust_N", "power_W",
    "axis_moment_Nm", "alpha_eff_min_deg", "alpha_eff_max_deg", "alpha_eff_r25_deg",
    "alpha_eff_r50_deg", "alpha_eff_r75_deg"};
constexpr const char* kTotalColumns[] = {"Fx_N", "Fy_N", "Fz_N", "Mx_Nm", "My_Nm", "Mz_Nm",
                                         "lift_N", "thrust_N", "power_W", "CL", "CT", "CFx",
                                         "CFz", "CMy", "CP"};
}  // namespace

HistorySize history_size(const Design& design) {
  const SimulationSettings& sim = design.simulation;
  HistorySize h;
  h.rows = static_cast<long long>(sim.steps_per_cycle) * sim.cycles_averaged;
  h.columns = std::size(kLeadingColumns) + design.wings.size() * std::size(kWingColumns) + std::size(kTotalColumns);
  h.spanwise = static_cast<std::size_t>(sim.elements);
  // The history's values and spanwise lift, and each wing's lifting-line matrices (influence
  // and Jacobian, elements^2 each) and unsteady wake.
  const double elements = static_cast<double>(sim.elements);
  const double wake = sim.trailing_wake == TrailingWakeModel::kUnsteady
                          ? TrailingWake::memory_bytes(sim.elements, sim.finite_span == FiniteSpanMode::kMirror)
                          : 0.0;
  h.memory_bytes = 8.0 * static_cast<double>(h.rows) * static_cast<double>(h.columns + h.spanwise) +
                   static_cast<double>(design.wings.size()) * (2.0 * 8.0 * elements * elements + wake);
  return h;
}

FlappingMAV::FlappingMAV(Design design) : design_(std::move(design)) {
  const std::string error = validate(design_);
  if (!error.empty()) throw std::invalid_argument(error);
  body_ = BodyKinematics(design_.body, design_.frequency_hz);
  for (const WingDesign& w : design_.wings) {
    wings_.emplace_back(w, design_.flight, design_.frequency_hz, design_.simulation);
    reference_area_ += 2.0 * wings_.back().area();
    PolarUse use;
    use.wing = w.name;
    if (const ReynoldsPolarSet* set = w.reynolds_set.get()) {
      use.polar = set->name();
      use.polar_min_deg = set->alpha_min_rad() / kDeg;
      use.polar_max_deg = set->alpha_max_rad() / kDeg;
      use.reynolds_set = true;
      use.set_reynolds_min = set->reynolds_min();
      use.set_reynolds_max = set->reynolds_max();
    } else {
      use.polar = w.airfoil->name();
      use.polar_min_deg = w.airfoil->alpha_min_rad() / kDeg;
      use.polar_max_deg = w.airfoil->alpha_max_rad() / kDeg;
    }
    polar_use_.push_back(use);
  }
  const std::size_t averaged =
      static_cast<std::size_t>(design_.simulation.steps_per_cycle) * design_.simulation.cycles_averaged;
  for (std::vector<double>* v : {&averaged_lift_, &averaged_thrust_, &averaged_power_})
    v->assign(averaged, 0.0);
  double chord_area = 0.0;
  for (const Wing& w : wings_) chord_area += 2.0 * w.area() * w.mean_chord();
  mean_chord_ = chord_area / reference_area_;
  reference_speed_ = design_.flight.speed;
  if (reference_speed_ == 0.0) {
    reference_speed_ = design_.flight.hover_reference_speed > 0.0
                           ? design_.flight.hover_reference_speed
                           : wings_.front().mean_tip_speed(design_.frequency_hz, 360);
  }
}

Coefficients FlappingMAV::coefficients(const Loads& l) const {
  const double q = 0.5 * design_.flight.density * reference_speed_ * reference_speed_;
  const double qs = q * reference_area_;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (!(qs > 0.0)) return {nan, nan, nan, nan, nan, nan, nan, nan, nan};
  const double qsc = qs * mean_chord_;
  return {l.lift / qs, l.thrust / qs, l.fx / qs, l.fy / qs, l.fz / qs,
          l.mx / qsc,  l.my / qsc,    l.mz / qsc, l.power / (qs * reference_speed_)};
}

namespace {
// Calls visit(set, quantity, value) for every named result, in summary_outputs() order
// (set is "" for propulsive_efficiency): the one list of names and values.
template <class Visit>
void visit_outputs(const Summary& s, Visit&& visit) {
  const std::pair<const char*, std::pair<const Loads*, const Coefficients*>> sets[] = {
      {"mean", {&s.mean, &s.mean_coefficients}},
      {"downstroke", {&s.downstroke, &s.downstroke_coefficients}},
      {"upstroke", {&s.upstroke, &s.upstroke_coefficients}}};
  for (const auto& [set, lc] : sets) {
    const Loads& l = *lc.first;
    const Coefficients& c = *lc.second;
    const std::pair<const char*, double> rows[] = {
        {"lift_N", l.lift}, {"thrust_N", l.thrust}, {"power_W", l.power}, {"Fx_N", l.fx},
        {"Fy_N", l.fy},     {"Fz_N", l.fz},         {"Mx_Nm", l.mx},      {"My_Nm", l.my},
        {"Mz_Nm", l.mz},    {"CL", c.cl},           {"CT", c.ct},         {"CP", c.cp},
        {"CFx", c.cfx},     {"CFz", c.cfz},         {"CMy", c.cmy}};
    for (const auto& [q, v] : rows) visit(set, q, v);
  }
  const std::pair<const char*, double> extremes[] = {
      {"lift_max_N", s.peak_lift},     {"lift_min_N", s.min_lift},
      {"thrust_max_N", s.peak_thrust}, {"thrust_min_N", s.min_thrust},
      {"power_max_W", s.peak_power},   {"power_min_W", s.min_power}};
  for (const auto& [q, v] : extremes) visit("extremes", q, v);
  visit("", "propulsive_efficiency", s.efficiency);
}
}  // namespace

const std::vector<std::string>& summary_output_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> out;
    visit_outputs(Summary{}, [&](const char* set, const char* quantity, double) {
      out.push_back(*set ? std::string(set) + "." + quantity : std::string(quantity));
    });
    return out;
  }();
  return names;
}

std::vector<double> summary_output_values(const Summary& s) {
  std::vector<double> out;
  out.reserve(summary_output_names().size());
  visit_outputs(s, [&](const char*, const char*, double v) { out.push_back(v); });
  return out;
}

std::vector<SummaryOutput> summary_outputs(const Summary& s) {
  const std::vector<std::string>& names = summary_output_names();
  const std::vector<double> values = summary_output_values(s);
  std::vector<SummaryOutput> out;
  for (std::size_t i = 0; i < names.size(); ++i) out.push_back({names[i], values[i]});
  return out;
}

std::vector<double> History::column(const std::string& name) const {
  const auto it = std::find(columns.begin(), columns.end(), name);
  if (it == columns.end()) throw std::out_of_range("the history has no column '" + name + "'");
  const std::size_t c = static_cast<std::size_t>(it - columns.begin());
  std::vector<double> out;
  for (std::size_t r = 0; r < rows(); ++r) out.push_back(values[r * columns.size() + c]);
  return out;
}

Summary FlappingMAV::simulate(History* history) {
  const auto clock_start = std::chrono::steady_clock::now();
  const SimulationSettings& sim = design_.simulation;
  const int total = sim.steps_per_cycle * sim.cycles;
  const int first_logged = sim.steps_per_cycle * (sim.cycles - sim.cycles_averaged);
  const double dt = 1.0 / (design_.frequency_hz * sim.steps_per_cycle);
  const double gamma = design_.flight.axis_angle_deg * kDeg;
  const std::size_t n_wings = wings_.size();

  if (history) {
    history->columns.assign(std::begin(kLeadingColumns), std::end(kLeadingColumns));
    for (const WingDesign& w : design_.wings)
      for (const char* c : kWingColumns) history->columns.push_back(w.name + "." + c);
    for (const char* c : kTotalColumns) history->columns.push_back(c);
    history->values.clear();
    history->values.reserve(history->columns.size() * static_cast<std::size_t>(total - first_logged));
    history->radii_m = wings_[0].radii();
    history->widths_m = wings_[0].widths();
    history->lift_per_span.clear();
    history->lift_per_span.reserve(history->radii_m.size() * static_cast<std::size_t>(total - first_logged));
  }

  Summary s;
  s.steps = total;
  int down_count = 0, up_count = 0;
  long long ll_iterations = 0;
  for (PolarUse& use : polar_use_) {
    use.out_of_range_fraction = 0.0;  // a count until the end
    use.alpha_min_deg = std::numeric_limits<double>::infinity();
    use.alpha_max_deg = -std::numeric_limits<double>::infinity();
    use.reynolds_outside_fraction = 0.0;  // a count until the end
    use.reynolds_min = use.reynolds_set ? std::numeric_limits<double>::infinity() : 0.0;
    use.reynolds_max = 0.0;
  }

  for (int k = 0; k < total; ++k) {
    const double t = k * dt;
    const bool logged = k >= first_logged;
    const BodyState body = body_.evaluate(t);
    const FlightPath path(gamma + body.pitch.value);
    Loads total_loads;
    double flap_rate = 0.0;
    for (std::size_t w = 0; w < n_wings; ++w) {
      const WingStep ws =
          k == 0 ? wings_[w].start(logged, body) : wings_[w].advance(t, dt, logged, body);
      if (!logged) continue;
      const Loads pair = pair_loads(ws, path);
      total_loads += pair;
      if (w == 0) flap_rate = ws.flap_rate;
      PolarUse& use = polar_use_[w];
      use.out_of_range_fraction += ws.out_of_range;
      use.alpha_min_deg = std::min(use.alpha_min_deg, ws.alpha_eff_min_deg);
      use.alpha_max_deg = std::max(use.alpha_max_deg, ws.alpha_eff_max_deg);
      if (use.reynolds_set) {
        use.reynolds_outside_fraction += ws.reynolds_outside;
        use.reynolds_min = std::min(use.reynolds_min, ws.reynolds_min);
        use.reynolds_max = std::max(use.reynolds_max, ws.reynolds_max);
      }
      ll_iterations += ws.lifting_line_iterations;
      if (!ws.lifting_line_converged) ++s.lifting_line_failures;
      if (history) {
        const double row[] = {ws.flap_deg,  ws.flap_rate / kDeg, ws.sweep_deg, ws.pitch_root_deg,
                              ws.pitch_tip_deg, ws.tip.x(), ws.tip.y(),  ws.tip.z(),
                              pair.fx,      pair.fz,     pair.my,     pair.lift,
                              pair.thrust,  pair.power,  2.0 * ws.axis_moment,
                              ws.alpha_eff_min_deg, ws.alpha_eff_max_deg,
                              ws.alpha_eff_station_deg[0], ws.alpha_eff_station_deg[1],
                              ws.alpha_eff_station_deg[2]};
        if (w == 0) {
          history->values.push_back(t);
          // From the step index: t f rounds to just below a whole number at cycle starts.
          history->values.push_back(static_cast<double>(k % sim.steps_per_cycle) / sim.steps_per_cycle);
          history->values.push_back(body.heave.value);
          history->values.push_back(body.pitch.value / kDeg);
          for (std::size_t i = 0; i < history->radii_m.size(); ++i) {
            const Eigen::Vector3d f = wings_[0].force_per_span(i);
            history->lift_per_span.push_back(path.lift(f.x(), f.z()));
          }
        }
        history->values.insert(history->values.end(), std::begin(row), std::end(row));
      }
    }
    if (!logged) continue;
    s.mean += total_loads;
    if (flap_rate < 0.0) {
      s.downstroke += total_loads;
      ++down_count;
    } else if (flap_rate > 0.0) {
      s.upstroke += total_loads;
      ++up_count;
    }
    const std::size_t sample = static_cast<std::size_t>(k - first_logged);
    averaged_lift_[sample] = total_loads.lift;
    averaged_thrust_[sample] = total_loads.thrust;
    averaged_power_[sample] = total_loads.power;
    if (!all_finite(total_loads)) s.finite = false;
    if (history) {
      const Coefficients c = coefficients(total_loads);
      const double row[] = {total_loads.fx,  total_loads.fy,     total_loads.fz, total_loads.mx,
                            total_loads.my,  total_loads.mz,     total_loads.lift,
                            total_loads.thrust, total_loads.power, c.cl, c.ct, c.cfx, c.cfz,
                            c.cmy, c.cp};
      history->values.insert(history->values.end(), std::begin(row), std::end(row));
    }
  }

  s.averaged_steps = total - first_logged;
  // The extremes between the steps too (cycle_extremes.hpp).
  const Extremes lift = periodic_extremes(averaged_lift_.data(), averaged_lift_.size());
  const Extremes thrust = periodic_extremes(averaged_thrust_.data(), averaged_thrust_.size());
  const Extremes power = periodic_extremes(averaged_power_.data(), averaged_power_.size());
  s.peak_lift = lift.max;
  s.min_lift = lift.min;
  s.peak_thrust = thrust.max;
  s.min_thrust = thrust.min;
  s.peak_power = power.max;
  s.min_power = power.min;
  s.mean *= 1.0 / s.averaged_steps;
  // No flapping, no strokes: their averages are undefined (NaN), not zero.
  const double nan = std::numeric_limits<double>::quiet_NaN();
  s.downstroke *= down_count > 0 ? 1.0 / down_count : nan;
  s.upstroke *= up_count > 0 ? 1.0 / up_count : nan;
  s.mean_coefficients = coefficients(s.mean);
  s.downstroke_coefficients = coefficients(s.downstroke);
  s.upstroke_coefficients = coefficients(s.upstroke);
  const double v = design_.flight.speed;
  s.efficiency = (s.mean.thrust > 0.0 && s.mean.power > 0.0 && v > 0.0)
                     ? s.mean.thrust * v / s.mean.power
                     : std::numeric_limits<double>::quiet_NaN();
  s.reference_speed = reference_speed_;
  s.reference_area = reference_area_;
  s.mean_chord = mean_chord_;
  // The counts become fractions; the vehicle's is over all wings' element-steps.
  double out_of_range = 0.0, element_steps = 0.0;
  for (std::size_t w = 0; w < n_wings; ++w) {
    const double steps = static_cast<double>(wings_[w].elements()) * s.averaged_steps;
    out_of_range += polar_use_[w].out_of_range_fraction;
    element_steps += steps;
    polar_use_[w].out_of_range_fraction /= steps;
    polar_use_[w].reynolds_outside_fraction /= steps;
  }
  s.out_of_range_fraction = out_of_range / element_steps;
  s.mean_lifting_line_iterations =
      static_cast<double>(ll_iterations) / (static_cast<double>(n_wings) * s.averaged_steps);
  s.run_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - clock_start).count();
  return s;
}

}  // namespace flapir#include "flapir/physics/trailing_wake.hpp"

