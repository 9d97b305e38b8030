// The flapping-wing design problem (see flapping_problem.hpp).
#include "flapir/study/flapping_problem.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "flapir/physics/flapping_mav.hpp"

namespace flapir::study {

namespace {

struct IntField {
  const char* name;
  int SimulationSettings::*member;
};
constexpr IntField kIntFields[] = {{"steps_per_cycle", &SimulationSettings::steps_per_cycle},
                                   {"cycles", &SimulationSettings::cycles},
                                   {"cycles_averaged", &SimulationSettings::cycles_averaged},
                                   {"elements", &SimulationSettings::elements}};

// The integer setting at `path` ("simulation.<name>"), or nullptr.
const IntField* integer_field(const std::string& path) {
  for (const IntField& f : kIntFields)
    if (path == std::string("simulation.") + f.name) return &f;
  return nullptr;
}

// Splits "a.b[2].c" into {"a", "b", "[2]", "c"}.
std::vector<std::string> split_path(const std::string& path) {
  std::vector<std::string> parts;
  std::string cur;
  for (char ch : path) {
    if (ch == '.' || ch == '[') {
      if (!cur.empty()) parts.push_back(cur);
      cur = ch == '[' ? "[" : "";
    } else if (ch == ']') {
      parts.push_back(cur + "]");
      cur.clear();
    } else {
      cur += ch;
    }
  }
  if (!cur.empty()) parts.push_back(cur);
  return parts;
}

bool parse_index(const std::string& part, std::size_t& index) {
  if (part.size() < 3 || part.front() != '[' || part.back() != ']') return false;
  const std::string digits = part.substr(1, part.size() - 2);
  if (digits.find_first_not_of("0123456789") != std::string::npos) return false;
  index = std::stoul(digits);
  return true;
}

template <typename Map>
double* pick(Map&& fields, const std::string& name, const std::string& where, std::string* error) {
  for (auto& [key, ptr] : fields)
    if (key == name) return ptr;
  if (error) {
    std::ostringstream os;
    os << "'" << name << "' is not a field of " << where << " (one of:";
    for (auto& [key, ptr] : fields) os << ' ' << key;
    os << ")";
    *error = os.str();
  }
  return nullptr;
}

double* motion_field(AngleMotion& m, const std::vector<std::string>& parts, std::size_t at,
                     const std::string& where, std::string* error) {
  if (at >= parts.size()) {
    if (error) *error = where + " needs a field (mean_deg, amplitude_deg, phase_deg, multiple, harmonics[i].*)";
    return nullptr;
  }
  std::size_t h = 0;
  std::size_t next = at;
  if (parts[at] == "harmonics") {
    if (at + 2 >= parts.size() || !parse_index(parts[at + 1], h)) {
      if (error) *error = where + ".harmonics needs [index].field";
      return nullptr;
    }
    next = at + 2;
  } else if (parts[at] == "mean_deg" && at + 1 == parts.size()) {
    return &m.mean_deg;
  }
  if (next + 1 != parts.size()) {
    if (error) *error = where + ": unexpected path after " + parts[next];
    return nullptr;
  }
  if (m.harmonics.size() <= h) {
    if (h > m.harmonics.size()) {
      if (error) *error = where + ".harmonics[" + std::to_string(h) + "] does not exist";
      return nullptr;
    }
    m.harmonics.push_back({0.0, 0.0, static_cast<double>(h + 1)});
  }
  Harmonic& hm = m.harmonics[h];
  const std::pair<const char*, double*> fields[] = {
      {"mean_deg", &m.mean_deg}, {"amplitude_deg", &hm.amplitude_deg},
      {"phase_deg", &hm.phase_deg}, {"multiple", &hm.multiple}};
  return pick(fields, parts[next], where, error);
}

// body_motion.heave.<amplitude_m|phase_deg|multiple> (the first harmonic) or
// body_motion.heave.harmonics[i].<field>; a harmonic one past the last is added.
double* heave_field(BodyMotion& b, const std::vector<std::string>& parts, std::string* error) {
  const std::string where = "body_motion.heave";
  std::size_t h = 0, at = 2;
  if (at < parts.size() && parts[at] == "harmonics") {
    if (at + 1 >= parts.size() || !parse_index(parts[at + 1], h)) {
      if (error) *error = where + ".harmonics needs [index].field";
      return nullptr;
    }
    at += 2;
  }
  if (at + 1 != parts.size()) {
    if (error) *error = where + " needs one field (amplitude_m, phase_deg, multiple, harmonics[i].*)";
    return nullptr;
  }
  if (h > b.heave.size()) {
    if (error) *error = where + ".harmonics[" + std::to_string(h) + "] does not exist";
    return nullptr;
  }
  if (h == b.heave.size()) b.heave.push_back({0.0, 0.0, static_cast<double>(h + 1)});
  HeaveHarmonic& hm = b.heave[h];
  const std::pair<const char*, double*> fields[] = {
      {"amplitude_m", &hm.amplitude_m}, {"phase_deg", &hm.phase_deg}, {"multiple", &hm.multiple}};
  return pick(fields, parts[at], where, error);
}

}  // namespace

bool is_integer_field(const std::string& path) {
  const std::string multiple = ".multiple";
  const bool harmonic_multiple = path.size() > multiple.size() &&
                                 path.compare(path.size() - multiple.size(), multiple.size(), multiple) == 0;
  return integer_field(path) != nullptr || harmonic_multiple;
}

namespace {

// The double field at `path` (integer settings are handled by set_design_value).
double* design_field(Design& d, const std::string& path, std::string* error) {
  const std::vector<std::string> parts = split_path(path);
  if (parts.empty()) {
    if (error) *error = "empty path";
    return nullptr;
  }
  const std::string& head = parts[0];
  if (head == "frequency_hz" && parts.size() == 1) return &d.frequency_hz;
  if (head == "flight" && parts.size() == 2) {
    const std::pair<const char*, double*> fields[] = {
        {"speed", &d.flight.speed}, {"density", &d.flight.density},
        {"axis_angle_deg", &d.flight.axis_angle_deg},
        {"hover_reference_speed", &d.flight.hover_reference_speed}};
    return pick(fields, parts[1], "flight", error);
  }
  if (head == "simulation" && parts.size() == 2) {
    if (error) *error = "'" + parts[1] + "' is not a numeric field of simulation (steps_per_cycle, cycles, cycles_averaged, elements)";
    return nullptr;
  }
  if (head == "body_motion" && parts.size() >= 2) {
    if (parts[1] == "pitch") return motion_field(d.body.pitch, parts, 2, "body_motion.pitch", error);
    if (parts[1] == "heave") return heave_field(d.body, parts, error);
    if (error) *error = "'" + parts[1] + "' is not a motion of body_motion (heave, pitch)";
    return nullptr;
  }
  std::size_t w = 0;
  if (head == "wings" && parts.size() >= 4 && parse_index(parts[1], w)) {
    if (w >= d.wings.size()) {
      if (error) *error = "wings[" + std::to_string(w) + "] does not exist (" + std::to_string(d.wings.size()) + " wings)";
      return nullptr;
    }
    WingDesign& wing = d.wings[w];
    const std::string where = "wings[" + std::to_string(w) + "]." + parts[2];
    if (parts[2] == "geometry" && parts.size() == 4) {
      WingGeometry& g = wing.geometry;
      const std::pair<const char*, double*> fields[] = {
          {"span", &g.span},           {"root_chord", &g.root_chord}, {"taper_ratio", &g.taper_ratio},
          {"pitch_axis", &g.pitch_axis}, {"moment_axis", &g.moment_axis}, {"root_x", &g.root_x},
          {"root_y", &g.root_y},       {"root_z", &g.root_z}};
      return pick(fields, parts[3], where, error);
    }
    if (parts[2] == "kinematics") {
      const std::pair<const char*, AngleMotion*> motions[] = {
          {"flap", &wing.kinematics.flap}, {"sweep", &wing.kinematics.sweep},
          {"pitch", &wing.kinematics.pitch}, {"twist", &wing.kinematics.twist}};
      for (const auto& [name, motion] : motions)
        if (parts[3] == name) return motion_field(*motion, parts, 4, where + "." + name, error);
      if (error) *error = "'" + parts[3] + "' is not a motion of " + where + " (flap, sweep, pitch, twist)";
      return nullptr;
    }
  }
  if (error) {
    *error = "'" + path + "' is not a design field (frequency_hz, flight.*, simulation.*, "
             "body_motion.heave.*, body_motion.pitch.*, wings[i].geometry.*, "
             "wings[i].kinematics.<flap|sweep|pitch|twist>.*)";
  }
  return nullptr;
}

}  // namespace

bool set_design_value(Design& d, const std::string& path, double value, std::string* error) {
  if (const IntField* f = integer_field(path)) {
    d.simulation.*f->member = static_cast<int>(std::lround(value));
    return true;
  }
  double* field = design_field(d, path, error);
  if (field) *field = value;
  return field != nullptr;
}

double design_value(const Design& design, const std::string& path) {
  if (const IntField* f = integer_field(path)) return design.simulation.*f->member;
  Design copy = design;
  const double* field = design_field(copy, path, nullptr);
  return field ? *field : std::numeric_limits<double>::quiet_NaN();
}

namespace {

// Place of output `name` in summary_output_names(); std::invalid_argument when there is none.
std::size_t output_place(const std::string& name) {
  const std::vector<std::string>& names = summary_output_names();
  const auto it = std::find(names.begin(), names.end(), name);
  if (it == names.end()) throw std::invalid_argument("unknown output '" + name + "'");
  return static_cast<std::size_t>(it - names.begin());
}

}  // namespace

FlappingProblem::FlappingProblem(Design base, std::vector<DesignVariable> variables,
                                 std::vector<Objective> objectives,
                                 std::vector<Constraint> constraints, double max_out_of_polar)
    : base_(std::move(base)),
      variables_(std::move(variables)),
      objectives_(std::move(objectives)),
      constraints_(std::move(constraints)),
      max_out_of_polar_(max_out_of_polar) {
  if (variables_.empty()) throw std::invalid_argument("at least one design variable is needed");
  if (objectives_.empty()) throw std::invalid_argument("at least one objective is needed");
  Design probe = base_;
  for (const DesignVariable& v : variables_) {
    std::string error;
    if (!set_design_value(probe, v.path, v.lower, &error)) throw std::invalid_argument(error);
    if (!(v.lower < v.upper))
      throw std::invalid_argument(v.path + ": the lower bound must be below the upper bound");
  }
  for (const Objective& o : objectives_) objective_output_.push_back(output_place(o.output));
  for (const Constraint& c : constraints_) constraint_output_.push_back(output_place(c.output));
}

std::vector<double> FlappingProblem::lower_bounds() const {
  std::vector<double> out;
  for (const DesignVariable& v : variables_) out.push_back(v.lower);
  return out;
}
std::vector<double> FlappingProblem::upper_bounds() const {
  std::vector<double> out;
  for (const DesignVariable& v : variables_) out.push_back(v.upper);
  return out;
}
std::vector<bool> FlappingProblem::integer_variables() const {
  std::vector<bool> out;
  for (const DesignVariable& v : variables_) out.push_back(v.integer || is_integer_field(v.path));
  return out;
}

Design FlappingProblem::design_at(const std::vector<double>& x) const {
  Design d = base_;
  for (std::size_t i = 0; i < variables_.size(); ++i) set_design_value(d, variables_[i].path, x[i], nullptr);
  return d;
}

double FlappingProblem::constraint_scale(std::size_t k) const {
  const double bound = constraints_[k].bound;
  return bound != 0.0 ? std::abs(bound) : 1.0;
}

double FlappingProblem::constraint_output(std::size_t k, double g) const {
  const Constraint& c = constraints_[k];
  return c.is_lower_bound ? c.bound - g * constraint_scale(k) : c.bound + g * constraint_scale(k);
}

opt::Evaluation FlappingProblem::evaluate(const std::vector<double>& x) const {
  try {
    return evaluation_of(FlappingMAV(design_at(x)).simulate());  // FlappingMAV validates
  } catch (const std::invalid_argument& invalid) {
    opt::Evaluation e;
    e.ok = false;
    e.failure = std::string("invalid design: ") + invalid.what();
    return e;
  }
}

opt::Evaluation FlappingProblem::evaluation_of(const Summary& s) const {
  opt::Evaluation e;
  e.ok = false;
  if (!s.finite) {
    e.failure = "non-finite loads";
    return e;
  }
  if (s.lifting_line_failures > 0) {
    e.failure = "lifting line did not converge on " + std::to_string(s.lifting_line_failures) + " steps";
    return e;
  }
  if (s.out_of_range_fraction > max_out_of_polar_) {
    e.failure = "angle of attack outside the polar on " +
                std::to_string(100.0 * s.out_of_range_fraction) + " % of element-steps";
    return e;
  }
  e.ok = true;
  const std::vector<double> outputs = summary_output_values(s);
  for (std::size_t k = 0; k < objectives_.size(); ++k) {
    const double v = outputs[objective_output_[k]];
    e.objectives.push_back(objectives_[k].maximize ? -v : v);
  }
  for (std::size_t k = 0; k < constraints_.size(); ++k) {
    const Constraint& c = constraints_[k];
    const double v = outputs[constraint_output_[k]];
    e.constraints.push_back((c.is_lower_bound ? c.bound - v : v - c.bound) / constraint_scale(k));
  }
  return e;
}

}  // namespace flapir::study
