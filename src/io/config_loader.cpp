// YAML design files: reading with file/line/key errors, and writing back.
//
// Structure and types are checked here; physical values are checked by flapir::validate()
// (one place), whose message names the key path; the loader maps that path back to its line.
#include "flapir/io/config_loader.hpp"

#include <yaml-cpp/yaml.h>

#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>

#include "flapir/io/atomic_file.hpp"
#include "flapir/io/number_text.hpp"
#include "flapir/io/input_error.hpp"
#include "flapir/io/polar_reader.hpp"
#include "yaml_section.hpp"

namespace flapir::io {

namespace fs = std::filesystem;

namespace {

using detail::join;
using detail::line_of;
using detail::nearest;
using detail::resolve;
using detail::Section;

// Reads a motion table file: rows "phase angle_deg" (phase in [0, 1) of a cycle).
std::vector<AngleSample> read_motion_table(const std::string& path, const std::string& key,
                                           const std::string& config, int config_line) {
  std::string text;
  try {
    text = read_input_file(path, "motion table", kMaxTableFileBytes);
  } catch (const InputError& e) {
    throw InputError(config, config_line, key, path + ": " + e.message());
  }
  std::istringstream in(text);
  std::vector<AngleSample> out;
  int line_no = 0;
  for (std::string line; std::getline(in, line);) {
    ++line_no;
    const auto hash = line.find('#');
    if (hash != std::string::npos) line = line.substr(0, hash);
    std::replace(line.begin(), line.end(), ',', ' ');
    std::istringstream is(line);
    std::string a, b;
    if (!(is >> a)) continue;
    if (out.empty() && a == "phase") continue;  // header
    char* end = nullptr;
    AngleSample s;
    s.phase = std::strtod(a.c_str(), &end);
    const bool ok_a = *end == '\0';
    if (!(is >> b)) throw InputError(path, line_no, "", "expected 'phase angle_deg'");
    s.angle_deg = std::strtod(b.c_str(), &end);
    if (!ok_a || *end != '\0') throw InputError(path, line_no, "", "expected two numbers");
    if (!(s.phase >= 0.0 && s.phase < 1.0))
      throw InputError(path, line_no, "", "phase must lie in [0, 1) (fraction of a cycle)");
    if (!out.empty() && !(s.phase > out.back().phase))
      throw InputError(path, line_no, "", "phases must increase strictly");
    if (!std::isfinite(s.angle_deg)) throw InputError(path, line_no, "", "angle is not finite");
    out.push_back(s);
  }
  if (out.size() < 3) throw InputError(path, 0, "", "a motion table needs at least 3 rows");
  return out;
}

// The harmonics of a Fourier series in `s` (an angle's or the heave's): one given by
// `<amplitude_key>` / phase_deg / multiple in s itself (which then needs its amplitude when
// `shorthand_needs_amplitude`), or a `harmonics` list of them, not both. H is Harmonic or
// HeaveHarmonic ({amplitude, phase_deg, multiple}); `unit` names the amplitude's unit.
template <class H>
std::vector<H> read_harmonics(const Section& s, const std::string& amplitude_key,
                              const std::string& unit, bool shorthand_needs_amplitude) {
  std::vector<H> out;
  const std::string fields = amplitude_key + "/phase_deg/multiple";
  const bool shorthand = s.has(amplitude_key) || s.has("phase_deg") || s.has("multiple");
  if (shorthand && s.has("harmonics"))
    throw InputError(s.file(), s.line(), s.key("harmonics"),
                     "give either " + fields + " or a harmonics list, not both");
  if (shorthand) {
    if (shorthand_needs_amplitude) s.require(amplitude_key, "the amplitude in " + unit);
    out.push_back({s.number(amplitude_key, 0.0), s.number("phase_deg", 0.0), s.number("multiple", 1.0)});
    for (const std::string& k : {amplitude_key, std::string("phase_deg"), std::string("multiple")})
      if (s.has(k)) s.lines()[s.key("harmonics[0].") + k] = line_of(s.raw(k));
  }
  if (s.has("harmonics")) {
    const YAML::Node list = s.raw("harmonics");
    if (!list.IsSequence())
      throw InputError(s.file(), line_of(list), s.key("harmonics"),
                       "expected a list of {" + amplitude_key + ", phase_deg, multiple}");
    for (std::size_t i = 0; i < list.size(); ++i) {
      Section h(list[i], s.key("harmonics[" + std::to_string(i) + "]"), s.file(), s.lines());
      h.only({amplitude_key, "phase_deg", "multiple"});
      h.require(amplitude_key, "the harmonic's amplitude in " + unit);
      out.push_back({h.number(amplitude_key, 0.0), h.number("phase_deg", 0.0), h.number("multiple", 1.0)});
    }
  }
  return out;
}

AngleMotion read_motion(const Section& s, const std::string& base_dir) {
  s.only({"mean_deg", "amplitude_deg", "phase_deg", "multiple", "harmonics", "table"});
  AngleMotion m;
  m.mean_deg = s.number("mean_deg", 0.0);
  m.harmonics = read_harmonics<Harmonic>(s, "amplitude_deg", "degrees", false);
  if (s.has("table")) {
    const YAML::Node t = s.raw("table");
    const std::string key = s.key("table");
    s.lines()[key] = line_of(t);
    if (t.IsScalar()) {
      m.table_source = resolve(base_dir, t.as<std::string>());
      m.table = read_motion_table(m.table_source, key, s.file(), line_of(t));
    } else if (t.IsSequence()) {
      for (std::size_t i = 0; i < t.size(); ++i) {
        const YAML::Node row = t[i];
        const std::string rk = key + "[" + std::to_string(i) + "]";
        s.lines()[rk + ".phase"] = s.lines()[rk + ".angle_deg"] = line_of(row);
        if (!row.IsSequence() || row.size() != 2)
          throw InputError(s.file(), line_of(row), rk, "expected [phase, angle_deg]");
        try {
          m.table.push_back({row[0].as<double>(), row[1].as<double>()});
        } catch (const YAML::Exception&) {
          throw InputError(s.file(), line_of(row), rk, "expected two numbers [phase, angle_deg]");
        }
      }
      m.table_source = "inline";
    } else {
      throw InputError(s.file(), line_of(t), key,
                       "expected a file name or a list of [phase, angle_deg] rows");
    }
  }
  return m;
}

// The vehicle's body motion (model.md §1): `heave` (a Fourier series in metres, up positive:
// amplitude_m/phase_deg/multiple or a harmonics list) and `pitch` (an angle motion without a mean:
// the mean attitude is flight.axis_angle_deg).
BodyMotion read_body_motion(const Section& s, const std::string& base_dir) {
  s.only({"heave", "pitch"});
  BodyMotion b;
  if (s.has("heave")) {
    const Section h = s.child("heave");
    h.only({"amplitude_m", "phase_deg", "multiple", "harmonics"});
    b.heave = read_harmonics<HeaveHarmonic>(h, "amplitude_m", "m", true);
    if (b.heave.empty())
      throw InputError(h.file(), h.line(), "body_motion.heave",
                       "expected amplitude_m (phase_deg, multiple) or a harmonics list");
  }
  if (s.has("pitch")) b.pitch = read_motion(s.child("pitch"), base_dir);
  return b;
}

// The wing's dynamic-stall model (model.md §6): `dynamic_stall: none | leishman_beddoes`
// (default leishman_beddoes), parameters derived from the airfoil's polar, each overridable
// under `dynamic_stall_parameters` by its OpenFAST UnsteadyAero name.
void read_dynamic_stall(const Section& s, WingDesign& w) {
  enum class Model { kNone, kLeishmanBeddoes };
  const Model model = s.choice<Model>("dynamic_stall", Model::kLeishmanBeddoes,
                                      {{"none", Model::kNone},
                                       {"leishman_beddoes", Model::kLeishmanBeddoes}});
  if (model == Model::kNone) {
    if (s.has("dynamic_stall_parameters"))
      throw InputError(s.file(), line_of(s.raw("dynamic_stall_parameters")),
                       s.key("dynamic_stall_parameters"),
                       "given, but dynamic_stall is none: remove them or set dynamic_stall: "
                       "leishman_beddoes");
    return;
  }
  std::vector<ParameterOverride> overrides;
  std::map<std::string, int> override_lines;
  if (s.has("dynamic_stall_parameters")) {
    const Section p = s.child("dynamic_stall_parameters");
    for (const std::string& name : p.keys()) {
      overrides.push_back({name, p.number(name, 0.0)});
      override_lines[name] = line_of(p.raw(name));
    }
  }
  try {
    if (w.reynolds_set) {
      w.dynamic_stall_set = std::make_shared<const LeishmanBeddoesSet>(w.reynolds_set, overrides);
      w.dynamic_stall = w.dynamic_stall_set->member(0);
    } else {
      w.dynamic_stall = std::make_shared<const LeishmanBeddoesAirfoil>(w.airfoil, overrides);
    }
  } catch (const DynamicStallError& e) {
    const std::string key = s.key("dynamic_stall_parameters." + e.key());
    const auto given = override_lines.find(e.key());
    const int line = given != override_lines.end() ? given->second
                     : s.has("dynamic_stall")      ? line_of(s.raw("dynamic_stall"))
                                                   : line_of(s.raw("airfoil"));
    throw InputError(s.file(), line, key,
                     std::string(e.what()) +
                         (given == override_lines.end() ? " (derived from the airfoil's polar)" : ""));
  }
}

// Whether two airfoil names are the same, ignoring case and runs of spaces ("NACA 8306" and
// "naca  8306").
bool same_name(const std::string& a, const std::string& b) {
  auto canonical = [](const std::string& x) {
    std::string out;
    for (const char c : x) {
      if (c == ' ' && (out.empty() || out.back() == ' ')) continue;
      out += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    }
    while (!out.empty() && out.back() == ' ') out.pop_back();
    return out;
  };
  return canonical(a) == canonical(b);
}

// One polar file of a wing (`airfoil: FILE`, or an entry of a Reynolds-number set), resolved
// against the design file's directory; its notes are passed on.
std::shared_ptr<const AirfoilPolar> read_wing_polar(const Section& s, const YAML::Node& node,
                                                    const std::string& key,
                                                    const std::string& base_dir,
                                                    std::vector<std::string>& notes,
                                                    PolarHeader* header) {
  if (!node.IsScalar())
    throw InputError(s.file(), line_of(node), key, "expected a polar file name");
  const std::string path = resolve(base_dir, node.as<std::string>());
  if (!fs::is_regular_file(path))
    throw InputError(s.file(), line_of(node), key,
                     (fs::exists(path) ? "not a polar file: " : "polar file not found: ") + path);
  std::shared_ptr<const AirfoilPolar> polar = read_polar(path);
  for (const std::string& n : polar->notes()) notes.push_back(path + ": " + n);
  if (header) *header = read_polar_header(path);
  return polar;
}

// A Reynolds-number set (`airfoil:` as a list): entries `FILE` (an XFOIL or XFLR5 polar whose
// header gives Re) or `{polar: FILE, reynolds: RE}`, in increasing Re, all of one airfoil.
std::shared_ptr<const ReynoldsPolarSet> read_polar_set(const Section& s, const std::string& base_dir,
                                                       std::vector<std::string>& notes) {
  const YAML::Node list = s.raw("airfoil");
  const std::string key = s.key("airfoil");
  if (list.size() < 2)
    throw InputError(s.file(), line_of(list), key,
                     "a Reynolds-number set lists at least 2 polars (one polar: airfoil: FILE)");
  std::vector<ReynoldsPolar> members;
  std::string first_airfoil;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string k = key + "[" + std::to_string(i) + "]";
    const YAML::Node entry = list[i];
    PolarHeader header;
    ReynoldsPolar m;
    // (No YAML::Node is reassigned here: yaml-cpp's assignment writes into the node referred to.)
    if (entry.IsMap()) {
      const Section e(entry, k, s.file(), s.lines());
      e.only({"polar", "reynolds"});
      e.require("polar", "the polar file");
      m.polar = read_wing_polar(s, e.raw("polar"), e.key("polar"), base_dir, notes, &header);
      if (e.has("reynolds")) {
        header.reynolds = e.number("reynolds", 0.0);
        if (!(std::isfinite(header.reynolds) && header.reynolds > 0.0))
          throw InputError(s.file(), line_of(e.raw("reynolds")), e.key("reynolds"),
                           "must be a Reynolds number > 0 (got " +
                               io::detail::number_text(header.reynolds) + ")");
      }
    } else {
      m.polar = read_wing_polar(s, entry, k, base_dir, notes, &header);
    }
    if (!(std::isfinite(header.reynolds) && header.reynolds > 0.0))
      throw InputError(s.file(), line_of(entry), k,
                       "no Reynolds number > 0 for " + m.polar->name() +
                           (std::isfinite(header.reynolds) ? " (its header says Re = " +
                                                                 io::detail::number_text(header.reynolds) + ")"
                                                           : " (its header gives none)") +
                           ": give {polar: FILE, reynolds: RE}");
    m.reynolds = header.reynolds;
    if (!members.empty()) {
      const double previous = members.back().reynolds;
      if (m.reynolds == previous)
        throw InputError(s.file(), line_of(entry), k,
                         "Reynolds number " + io::detail::number_text(m.reynolds) + " given twice (also " +
                             key + "[" + std::to_string(i - 1) + "])");
      if (m.reynolds < previous)
        throw InputError(s.file(), line_of(entry), k,
                         "Reynolds numbers must increase down the list: " +
                             io::detail::number_text(m.reynolds) + " after " +
                             io::detail::number_text(previous));
    }
    if (!header.airfoil.empty()) {
      if (first_airfoil.empty()) {
        first_airfoil = header.airfoil;
      } else if (!same_name(header.airfoil, first_airfoil)) {
        throw InputError(s.file(), line_of(entry), k,
                         "polar of " + header.airfoil + ", but the set's first polar with a name is of " +
                             first_airfoil + " (a set is one airfoil at several Reynolds numbers)");
      }
    }
    members.push_back(m);
  }
  try {
    return std::make_shared<const ReynoldsPolarSet>(std::move(members));
  } catch (const std::invalid_argument& e) {
    throw InputError(s.file(), line_of(list), key, e.what());
  }
}

WingDesign read_wing(const Section& s, const std::string& base_dir, std::size_t index,
                     std::vector<std::string>& notes) {
  s.only({"name", "airfoil", "dynamic_stall", "dynamic_stall_parameters", "geometry",
          "kinematics"});
  WingDesign w;
  w.name = s.text("name", "wing" + std::to_string(index));
  if (w.name.empty() || w.name.find_first_of(",\"") != std::string::npos)
    throw InputError(s.file(), line_of(s.raw("name")), s.key("name"),
                     "a wing name must be non-empty, without commas or quotes (it prefixes CSV columns)");
  s.require("airfoil",
            "a polar file (XFOIL, XFLR5 or columns), 'thin_airfoil', or a list of polars at "
            "several Reynolds numbers");
  if (s.raw("airfoil").IsSequence()) {
    w.reynolds_set = read_polar_set(s, base_dir, notes);
    w.airfoil = w.reynolds_set->members().front().polar;
  } else if (s.text("airfoil", "") == "thin_airfoil") {
    w.airfoil = std::make_shared<const AirfoilPolar>(AirfoilPolar::thin_airfoil());
  } else {
    w.airfoil = read_wing_polar(s, s.raw("airfoil"), s.key("airfoil"), base_dir, notes, nullptr);
  }
  read_dynamic_stall(s, w);

  s.require("geometry", "the wing's span, chord and axes");
  const Section g = s.child("geometry");
  g.only({"span", "planform", "root_chord", "taper_ratio", "chord_table", "pitch_axis",
          "moment_axis", "root_x", "root_y", "root_z"});
  WingGeometry& geo = w.geometry;
  g.require("span", "root-to-tip length in m");
  geo.span = g.number("span", 0.0);
  geo.planform = g.choice<Planform>("planform", Planform::kRectangular,
                                    {{"rectangular", Planform::kRectangular},
                                     {"tapered", Planform::kTapered},
                                     {"elliptic", Planform::kElliptic},
                                     {"tabulated", Planform::kTabulated}});
  if (geo.planform == Planform::kTabulated) {
    g.require("chord_table", "a list of [r_over_R, chord] rows for a tabulated planform");
    const YAML::Node t = g.raw("chord_table");
    if (!t.IsSequence())
      throw InputError(g.file(), line_of(t), g.key("chord_table"), "expected a list of [r_over_R, chord]");
    for (std::size_t i = 0; i < t.size(); ++i) {
      const std::string rk = g.key("chord_table[" + std::to_string(i) + "]");
      g.lines()[rk + ".chord"] = g.lines()[rk + ".r_over_R"] = line_of(t[i]);
      if (!t[i].IsSequence() || t[i].size() != 2)
        throw InputError(g.file(), line_of(t[i]), rk, "expected [r_over_R, chord]");
      try {
        geo.chord_table.push_back({t[i][0].as<double>(), t[i][1].as<double>()});
      } catch (const YAML::Exception&) {
        throw InputError(g.file(), line_of(t[i]), rk, "expected two numbers [r_over_R, chord]");
      }
    }
  } else {
    g.require("root_chord", "chord at the root in m");
    geo.root_chord = g.number("root_chord", 0.0);
  }
  geo.taper_ratio = g.number("taper_ratio", 1.0);
  geo.pitch_axis = g.number("pitch_axis", geo.pitch_axis);
  geo.moment_axis = g.number("moment_axis", geo.pitch_axis);
  geo.root_x = g.number("root_x", 0.0);
  geo.root_y = g.number("root_y", 0.0);
  geo.root_z = g.number("root_z", 0.0);
  g.lines()[g.key("root")] = g.line();

  if (s.has("kinematics")) {
    const Section k = s.child("kinematics");
    k.only({"flap", "sweep", "pitch", "twist"});
    AngleMotion* motions[] = {&w.kinematics.flap, &w.kinematics.sweep, &w.kinematics.pitch,
                              &w.kinematics.twist};
    const char* names[] = {"flap", "sweep", "pitch", "twist"};
    for (int i = 0; i < 4; ++i)
      if (k.has(names[i])) *motions[i] = read_motion(k.child(names[i]), base_dir);
  }
  return w;
}

// Maps a validate() message "<path> must be ..." to the line of <path> (or its parent).
[[noreturn]] void raise_invalid(const std::string& file, const std::string& message,
                                const std::map<std::string, int>& lines) {
  std::string path = message.substr(0, message.find(' '));
  std::string rest = message.substr(path.size() + 1);
  for (std::string p = path;;) {
    if (auto it = lines.find(p); it != lines.end()) throw InputError(file, it->second, path, rest);
    const auto cut = p.find_last_of(".[");
    if (cut == std::string::npos) break;
    p = p.substr(0, cut);
  }
  throw InputError(file, 0, path, rest);
}

// The design of the document `root` read from `path`, its relative file names resolved
// against `base_dir`.
LoadedDesign read_design(const YAML::Node& root, const std::string& path, const std::string& base_dir) {
  std::map<std::string, int> lines;
  LoadedDesign out;
  Design& d = out.design;
  const Section top(root, "", path, lines);
  top.only({"flight", "frequency_hz", "body_motion", "wings", "simulation"});

  top.require("flight", "speed (m/s) and density (kg/m^3)");
  const Section f = top.child("flight");
  f.only({"speed", "density", "viscosity", "axis_angle_deg", "hover_reference_speed"});
  f.require("speed", "flight speed V_inf in m/s (0 for hover)");
  f.require("density", "air density in kg/m^3 (1.225 at sea level)");
  d.flight.speed = f.number("speed", 0.0);
  d.flight.density = f.number("density", 0.0);
  d.flight.viscosity = f.number("viscosity", d.flight.viscosity);
  d.flight.axis_angle_deg = f.number("axis_angle_deg", 0.0);
  d.flight.hover_reference_speed = f.number("hover_reference_speed", 0.0);

  top.require("frequency_hz", "flapping frequency in Hz");
  d.frequency_hz = top.number("frequency_hz", 0.0);
  if (top.has("body_motion")) d.body = read_body_motion(top.child("body_motion"), base_dir);

  if (top.has("simulation")) {
    const Section s = top.child("simulation");
    s.only({"steps_per_cycle", "cycles", "cycles_averaged", "elements", "spacing",
            "finite_span", "trailing_wake", "lifting_line_tolerance", "lifting_line_max_iterations", "wagner"});
    SimulationSettings& sim = d.simulation;
    sim.steps_per_cycle = s.integer("steps_per_cycle", sim.steps_per_cycle);
    sim.cycles = s.integer("cycles", sim.cycles);
    sim.cycles_averaged = s.integer("cycles_averaged", sim.cycles_averaged);
    sim.elements = s.integer("elements", sim.elements);
    sim.spacing = s.choice<ElementSpacing>(
        "spacing", sim.spacing, {{"cosine", ElementSpacing::kCosine}, {"uniform", ElementSpacing::kUniform}});
    sim.finite_span = s.choice<FiniteSpanMode>("finite_span", sim.finite_span,
                                               {{"mirror", FiniteSpanMode::kMirror},
                                                {"half_span", FiniteSpanMode::kHalfSpan},
                                                {"none", FiniteSpanMode::kNone}});
    sim.trailing_wake = s.choice<TrailingWakeModel>(
        "trailing_wake", sim.trailing_wake,
        {{"unsteady", TrailingWakeModel::kUnsteady}, {"quasi_steady", TrailingWakeModel::kQuasiSteady}});
    sim.lifting_line_tolerance = s.number("lifting_line_tolerance", sim.lifting_line_tolerance);
    sim.lifting_line_max_iterations =
        s.integer("lifting_line_max_iterations", sim.lifting_line_max_iterations);
    sim.wagner = s.choice<WagnerModel>("wagner", sim.wagner,
                                       {{"accurate", WagnerModel::kAccurate}, {"jones", WagnerModel::kJones}});
  }

  top.require("wings", "a list of wings");
  const YAML::Node wings = top.raw("wings");
  if (!wings.IsSequence() || wings.size() == 0)
    throw InputError(path, line_of(wings), "wings", "expected a non-empty list of wings");
  lines["wings"] = line_of(wings);
  for (std::size_t i = 0; i < wings.size(); ++i) {
    const Section w(wings[i], "wings[" + std::to_string(i) + "]", path, lines);
    d.wings.push_back(read_wing(w, base_dir, i, out.notes));
    for (std::size_t j = 0; j < i; ++j) {
      if (d.wings[j].name == d.wings[i].name)
        throw InputError(path, w.has("name") ? line_of(w.raw("name")) : w.line(), w.key("name"),
                         "wing name '" + d.wings[i].name + "' is already used by wings[" +
                             std::to_string(j) + "] (names prefix the history columns)");
    }
  }

  const std::string error = validate(d);
  if (!error.empty()) raise_invalid(path, error, lines);
  out.lines = std::move(lines);
  return out;
}

}  // namespace

LoadedDesign load_design(const std::string& path) {
  return read_design(detail::load_yaml_file(path, "design file"), path,
                     fs::path(path).parent_path().string());
}

LoadedDesign load_design_text(const std::string& text, const std::string& source_name,
                              const std::string& base_dir) {
  if (text.size() > kMaxYamlFileBytes)
    throw InputError(source_name, 0, "", "the design is larger than " +
                                             std::to_string(kMaxYamlFileBytes) + " bytes");
  return read_design(detail::parse_yaml_text(text, source_name, "design"), source_name, base_dir);
}

namespace {

void emit_motion(YAML::Emitter& e, const char* name, const AngleMotion& m) {
  e << YAML::Key << name << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "mean_deg" << YAML::Value << m.mean_deg;
  if (!m.harmonics.empty()) {
    e << YAML::Key << "harmonics" << YAML::Value << YAML::BeginSeq;
    for (const Harmonic& h : m.harmonics)
      e << YAML::Flow << YAML::BeginMap << YAML::Key << "amplitude_deg" << YAML::Value
        << h.amplitude_deg << YAML::Key << "phase_deg" << YAML::Value << h.phase_deg
        << YAML::Key << "multiple" << YAML::Value << h.multiple << YAML::EndMap;
    e << YAML::EndSeq;
  }
  if (!m.table.empty()) {
    e << YAML::Key << "table" << YAML::Value << YAML::BeginSeq;
    for (const AngleSample& s : m.table)
      e << YAML::Flow << YAML::BeginSeq << s.phase << s.angle_deg << YAML::EndSeq;
    e << YAML::EndSeq;
  }
  e << YAML::EndMap;
}

const char* name_of(Planform p) {
  switch (p) {
    case Planform::kRectangular: return "rectangular";
    case Planform::kTapered: return "tapered";
    case Planform::kElliptic: return "elliptic";
    case Planform::kTabulated: return "tabulated";
  }
  return "rectangular";
}

}  // namespace

void write_design(const Design& d, const std::string& path) {
  YAML::Emitter e;
  e.SetDoublePrecision(17);
  e << YAML::BeginMap;
  e << YAML::Key << "flight" << YAML::Value << YAML::BeginMap
    << YAML::Key << "speed" << YAML::Value << d.flight.speed
    << YAML::Key << "density" << YAML::Value << d.flight.density
    << YAML::Key << "viscosity" << YAML::Value << d.flight.viscosity
    << YAML::Key << "axis_angle_deg" << YAML::Value << d.flight.axis_angle_deg
    << YAML::Key << "hover_reference_speed" << YAML::Value << d.flight.hover_reference_speed
    << YAML::EndMap;
  e << YAML::Key << "frequency_hz" << YAML::Value << d.frequency_hz;
  if (!d.body.empty()) {
    e << YAML::Key << "body_motion" << YAML::Value << YAML::BeginMap;
    if (!d.body.heave.empty()) {
      e << YAML::Key << "heave" << YAML::Value << YAML::BeginMap << YAML::Key << "harmonics"
        << YAML::Value << YAML::BeginSeq;
      for (const HeaveHarmonic& h : d.body.heave)
        e << YAML::Flow << YAML::BeginMap << YAML::Key << "amplitude_m" << YAML::Value
          << h.amplitude_m << YAML::Key << "phase_deg" << YAML::Value << h.phase_deg
          << YAML::Key << "multiple" << YAML::Value << h.multiple << YAML::EndMap;
      e << YAML::EndSeq << YAML::EndMap;
    }
    emit_motion(e, "pitch", d.body.pitch);
    e << YAML::EndMap;
  }
  const SimulationSettings& s = d.simulation;
  e << YAML::Key << "simulation" << YAML::Value << YAML::BeginMap
    << YAML::Key << "steps_per_cycle" << YAML::Value << s.steps_per_cycle
    << YAML::Key << "cycles" << YAML::Value << s.cycles
    << YAML::Key << "cycles_averaged" << YAML::Value << s.cycles_averaged
    << YAML::Key << "elements" << YAML::Value << s.elements
    << YAML::Key << "spacing" << YAML::Value
    << (s.spacing == ElementSpacing::kUniform ? "uniform" : "cosine")
    << YAML::Key << "finite_span" << YAML::Value
    << (s.finite_span == FiniteSpanMode::kNone       ? "none"
        : s.finite_span == FiniteSpanMode::kHalfSpan ? "half_span"
                                                     : "mirror")
    << YAML::Key << "trailing_wake" << YAML::Value
    << (s.trailing_wake == TrailingWakeModel::kUnsteady ? "unsteady" : "quasi_steady")
    << YAML::Key << "lifting_line_tolerance" << YAML::Value << s.lifting_line_tolerance
    << YAML::Key << "lifting_line_max_iterations" << YAML::Value << s.lifting_line_max_iterations
    << YAML::Key << "wagner" << YAML::Value << (s.wagner == WagnerModel::kJones ? "jones" : "accurate")
    << YAML::EndMap;
  e << YAML::Key << "wings" << YAML::Value << YAML::BeginSeq;
  for (const WingDesign& w : d.wings) {
    const WingGeometry& g = w.geometry;
    e << YAML::BeginMap << YAML::Key << "name" << YAML::Value << w.name;
    if (w.reynolds_set) {
      e << YAML::Key << "airfoil" << YAML::Value << YAML::BeginSeq;
      for (const ReynoldsPolar& m : w.reynolds_set->members())
        e << YAML::Flow << YAML::BeginMap << YAML::Key << "polar" << YAML::Value
          << fs::absolute(m.polar->name()).string() << YAML::Key << "reynolds" << YAML::Value
          << m.reynolds << YAML::EndMap;
      e << YAML::EndSeq;
    } else {
      const std::string airfoil = w.airfoil->name() == AirfoilPolar::thin_airfoil().name()
                                      ? "thin_airfoil"
                                      : fs::absolute(w.airfoil->name()).string();
      e << YAML::Key << "airfoil" << YAML::Value << airfoil;
    }
    e << YAML::Key << "dynamic_stall" << YAML::Value
      << (w.dynamic_stall ? "leishman_beddoes" : "none");
    if (w.dynamic_stall && !w.dynamic_stall->overrides().empty()) {
      e << YAML::Key << "dynamic_stall_parameters" << YAML::Value << YAML::BeginMap;
      for (const ParameterOverride& o : w.dynamic_stall->overrides())
        e << YAML::Key << o.name << YAML::Value << o.value;
      e << YAML::EndMap;
    }
    e << YAML::Key << "geometry" << YAML::Value << YAML::BeginMap
      << YAML::Key << "span" << YAML::Value << g.span
      << YAML::Key << "planform" << YAML::Value << name_of(g.planform);
    if (g.planform == Planform::kTabulated) {
      e << YAML::Key << "chord_table" << YAML::Value << YAML::BeginSeq;
      for (const ChordStation& c : g.chord_table)
        e << YAML::Flow << YAML::BeginSeq << c.r_over_R << c.chord << YAML::EndSeq;
      e << YAML::EndSeq;
    } else {
      e << YAML::Key << "root_chord" << YAML::Value << g.root_chord;
    }
    e << YAML::Key << "taper_ratio" << YAML::Value << g.taper_ratio
      << YAML::Key << "pitch_axis" << YAML::Value << g.pitch_axis
      << YAML::Key << "moment_axis" << YAML::Value << g.moment_axis
      << YAML::Key << "root_x" << YAML::Value << g.root_x
      << YAML::Key << "root_y" << YAML::Value << g.root_y
      << YAML::Key << "root_z" << YAML::Value << g.root_z << YAML::EndMap;
    e << YAML::Key << "kinematics" << YAML::Value << YAML::BeginMap;
    emit_motion(e, "flap", w.kinematics.flap);
    emit_motion(e, "sweep", w.kinematics.sweep);
    emit_motion(e, "pitch", w.kinematics.pitch);
    emit_motion(e, "twist", w.kinematics.twist);
    e << YAML::EndMap << YAML::EndMap;
  }
  e << YAML::EndSeq << YAML::EndMap;
  write_file_atomically(path, std::string(e.c_str()) + "\n");
}

}  // namespace flapir::io
