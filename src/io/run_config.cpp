// Optimisation run files: reading with file/line/key errors, and writing back.
#include "flapir/io/run_config.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <span>

#include "flapir/physics/flapping_mav.hpp"
#include "flapir/io/atomic_file.hpp"
#include "flapir/io/config_loader.hpp"
#include "flapir/io/input_error.hpp"
#include "yaml_section.hpp"

namespace flapir::io {

namespace fs = std::filesystem;
using detail::line_of;
using detail::nearest;
using detail::Section;

namespace {

const std::vector<std::pair<std::string, opt::Algorithm>> kAlgorithms = {
    {"lshade_nlpsr", opt::Algorithm::kLshadeNlpsr},
    {"lshade", opt::Algorithm::kLshade},
    {"jso", opt::Algorithm::kJso},
    {"classic", opt::Algorithm::kClassic},
    {"demo", opt::Algorithm::kDemo}};
// The settings of the classic DE and DEMO alone.
constexpr const char* kClassicKeys[] = {"strategy", "crossover", "F", "CR", "self_adaptive"};
const std::vector<std::pair<std::string, opt::Strategy>> kStrategies = {
    {"rand/1", opt::Strategy::kRand1},
    {"best/1", opt::Strategy::kBest1},
    {"current-to-best/1", opt::Strategy::kCurrentToBest1},
    {"rand/2", opt::Strategy::kRand2}};
const std::vector<std::pair<std::string, opt::Crossover>> kCrossovers = {
    {"binomial", opt::Crossover::kBinomial}, {"exponential", opt::Crossover::kExponential}};
// DeSettings fields whose run-file key differs (the others are named alike).
constexpr std::pair<const char*, const char*> kDeSettingKeys[] = {
    {"max_generations", "generations"}, {"archive_capacity", "archive"}};
const std::vector<std::pair<std::string, opt::LocalAlgorithm>> kLocalAlgorithms = {
    {"auto", opt::LocalAlgorithm::kAuto},
    {"bobyqa", opt::LocalAlgorithm::kBobyqa},
    {"cobyla", opt::LocalAlgorithm::kCobyla}};

template <typename Enum>
std::string name_of(Enum value, const std::vector<std::pair<std::string, Enum>>& options) {
  for (const auto& [name, v] : options)
    if (v == value) return name;
  return options.front().first;
}

std::string checked_output(const Section& s, const std::string& key) {
  s.require(key, "a solver output, e.g. mean.lift_N or propulsive_efficiency");
  const std::string name = s.text(key, "");
  const std::vector<std::string>& names = summary_output_names();
  if (std::find(names.begin(), names.end(), name) == names.end())
    throw InputError(s.file(), line_of(s.raw(key)), s.key(key),
                     "unknown output '" + name + "'; did you mean '" + nearest(name, names) +
                         "'? (outputs: mean|downstroke|upstroke.<lift_N, thrust_N, power_W, "
                         "Fx_N .. Mz_Nm, CL, CT, CP, CFx, CFz, CMy>, extremes.<lift|thrust_max_N, "
                         "lift|thrust_min_N, power_max_W, power_min_W>, propulsive_efficiency)");
  return name;
}

// The entries of the list at `key` (of `what`), at least one when `required`.
std::vector<Section> items(const Section& top, const std::string& key, const std::string& what,
                           bool required = true) {
  const YAML::Node list = top.sequence(key, what);
  if (required && list.size() == 0)
    throw InputError(top.file(), line_of(list), key, "expected at least one " + what);
  std::vector<Section> out;
  for (std::size_t i = 0; i < list.size(); ++i)
    out.emplace_back(list[i], key + "[" + std::to_string(i) + "]", top.file(), top.lines());
  return out;
}

// Throws the InputError for a settings message that starts with the field at fault
// (DeSettings::validate, RefinementSettings::validate), naming the field by its key in
// section `s` (`file_keys`: fields whose key differs) at that key's line.
[[noreturn]] void settings_error(const Section& s, const std::string& error,
                                 std::span<const std::pair<const char*, const char*>> file_keys) {
  const std::size_t end = error.find_first_of(" ,");
  std::string key = error.substr(0, end);
  for (const auto& [field, file_key] : file_keys)
    if (key == field) key = file_key;
  throw InputError(s.file(), s.has(key) ? line_of(s.raw(key)) : s.line(), s.key(key),
                   key + error.substr(end));
}

}  // namespace

study::FlappingProblem make_problem(const RunConfig& config) {
  return study::FlappingProblem(config.base, config.variables, config.objectives, config.constraints,
                                config.max_out_of_polar_fraction);
}

std::string algorithm_name(opt::Algorithm algorithm) { return name_of(algorithm, kAlgorithms); }
std::optional<opt::Algorithm> algorithm_of_name(const std::string& name) {
  for (const auto& [text, algorithm] : kAlgorithms)
    if (text == name) return algorithm;
  return std::nullopt;
}
std::string strategy_name(opt::Strategy strategy) { return name_of(strategy, kStrategies); }
std::string crossover_name(opt::Crossover crossover) { return name_of(crossover, kCrossovers); }

RunConfig load_run_config(const std::string& path) {
  const YAML::Node root = detail::load_yaml_file(path, "run file");
  std::map<std::string, int> lines;
  const Section top(root, "", path, lines);
  top.only({"design", "set", "variables", "objectives", "constraints", "optimizer", "refinement",
            "evaluation"});
  RunConfig c;
  c.file = path;

  top.require("design", "the base design file (the flapir simulate schema)");
  c.design_file = detail::resolve(fs::path(path).parent_path().string(), top.text("design", ""));
  try {
    c.base = load_design(c.design_file).design;
  } catch (const InputError& e) {
    if (e.file() == c.design_file && e.line() == 0 && e.key().empty())
      throw InputError(path, line_of(top.raw("design")), "design", c.design_file + ": " + e.message());
    throw;
  }

  if (top.has("set")) {
    // Fixed design values: the base design with these changed, for this run only.
    const Section set = top.child("set");
    for (const std::string& field : set.keys()) {
      const double value = set.number(field, 0.0);
      const int line = line_of(set.raw(field));
      std::string error;
      if (!study::set_design_value(c.base, field, value, &error))
        throw InputError(path, line, set.key(field), error);
      const std::string invalid = validate(c.base);
      if (!invalid.empty())
        throw InputError(path, line, set.key(field), "with this value the design is invalid: " + invalid);
      c.fixed.emplace_back(field, value);
    }
  }

  top.require("variables", "a list of {path, min, max[, integer]}");
  for (const Section& v : items(top, "variables", "design variable")) {
    v.only({"path", "min", "max", "integer"});
    v.require("path", "a design field, e.g. frequency_hz or wings[0].kinematics.flap.amplitude_deg");
    v.require("min", "the variable's lower bound");
    v.require("max", "the variable's upper bound");
    study::DesignVariable dv;
    dv.path = v.text("path", "");
    dv.lower = v.number("min", 0.0);
    dv.upper = v.number("max", 0.0);
    dv.integer = v.boolean("integer", study::is_integer_field(dv.path));
    if (!dv.integer && study::is_integer_field(dv.path))
      throw InputError(path, line_of(v.raw("integer")), v.key("integer"),
                       "'" + dv.path + "' takes whole numbers only: integer must be true");
    const int path_line = line_of(v.raw("path"));
    for (const auto& [field, value] : c.fixed)
      if (field == dv.path)
        throw InputError(path, path_line, v.key("path"), "'" + dv.path + "' is fixed by set: it cannot also vary");
    for (const study::DesignVariable& other : c.variables)
      if (other.path == dv.path)
        throw InputError(path, path_line, v.key("path"), "'" + dv.path + "' is already a variable");
    if (!(std::isfinite(dv.lower) && std::isfinite(dv.upper) && dv.lower < dv.upper))
      throw InputError(path, line_of(v.raw("max")), v.key("max"),
                       "bounds must be finite with min < max");
    for (const double bound : {dv.lower, dv.upper}) {
      Design probe = c.base;
      std::string error;
      if (!study::set_design_value(probe, dv.path, bound, &error))
        throw InputError(path, path_line, v.key("path"), error);
      const std::string invalid = validate(probe);
      if (!invalid.empty()) {
        const char* key = bound == dv.lower ? "min" : "max";
        throw InputError(path, line_of(v.raw(key)), v.key(key),
                         "at this bound the design is invalid: " + invalid);
      }
    }
    c.variables.push_back(dv);
  }

  top.require("objectives", "a list of {output, goal: minimize|maximize}");
  for (const Section& o : items(top, "objectives", "objective")) {
    o.only({"output", "goal"});
    study::Objective ob;
    ob.output = checked_output(o, "output");
    o.require("goal", "minimize or maximize");
    ob.maximize = o.choice<bool>("goal", false, {{"minimize", false}, {"maximize", true}});
    c.objectives.push_back(ob);
  }

  if (top.has("constraints") && !top.raw("constraints").IsNull()) {
    for (const Section& k : items(top, "constraints", "{output, min|max}", false)) {
      k.only({"output", "min", "max"});
      study::Constraint ct;
      ct.output = checked_output(k, "output");
      if (k.has("min") == k.has("max"))
        throw InputError(path, k.line(), k.key("min"),
                         "give exactly one of min (output >= min) or max (output <= max)");
      ct.is_lower_bound = k.has("min");
      ct.bound = k.number(ct.is_lower_bound ? "min" : "max", 0.0);
      if (!std::isfinite(ct.bound))
        throw InputError(path, line_of(k.raw(ct.is_lower_bound ? "min" : "max")),
                         k.key(ct.is_lower_bound ? "min" : "max"), "the bound must be finite");
      c.constraints.push_back(ct);
    }
  }

  opt::DeSettings& de = c.optimizer;
  // L-SHADE-NLPSR for one objective, DEMO for several; a file that sets the classic DE's own keys
  // without naming an algorithm means the classic DE (GDE3 for several objectives), as files
  // did before there was a choice.
  const bool multi = c.objectives.size() > 1;
  de.algorithm = multi ? opt::Algorithm::kDemo : opt::Algorithm::kLshadeNlpsr;
  if (top.has("optimizer")) {
    const Section s = top.child("optimizer");
    s.only({"algorithm", "strategy", "crossover", "population", "F", "CR", "self_adaptive",
            "generations", "max_evaluations", "tolerance", "seed", "archive", "hypervolume_reference"});
    const char* classic_key = nullptr;
    for (const char* k : kClassicKeys)
      if (!classic_key && s.has(k)) classic_key = k;
    if (classic_key && !s.has("algorithm")) de.algorithm = opt::Algorithm::kClassic;
    de.algorithm = s.choice("algorithm", de.algorithm, kAlgorithms);
    if (opt::is_success_history(de.algorithm)) {
      if (classic_key)
        throw InputError(path, line_of(s.raw(classic_key)), s.key(classic_key),
                         "applies to algorithm: classic or demo only (" + algorithm_name(de.algorithm) +
                             " adapts its own F and CR and uses current-to-pbest/1 with binomial "
                             "crossover)");
      if (multi)
        throw InputError(path, line_of(s.raw("algorithm")), s.key("algorithm"),
                         algorithm_name(de.algorithm) +
                             " is single-objective; several objectives need algorithm: demo (the "
                             "default) or classic (GDE3)");
    }
    if (de.algorithm == opt::Algorithm::kDemo && !multi)
      throw InputError(path, line_of(s.raw("algorithm")), s.key("algorithm"),
                       "demo is for several objectives; one objective needs lshade_nlpsr (the "
                       "default), lshade, jso or classic");
    de.strategy = s.choice("strategy", de.strategy, kStrategies);
    de.crossover = s.choice("crossover", de.crossover, kCrossovers);
    de.population = s.integer("population", de.population);
    de.f = s.number("F", de.f);
    de.cr = s.number("CR", de.cr);
    de.self_adaptive = s.boolean("self_adaptive", de.self_adaptive);
    de.max_generations = s.integer("generations", de.max_generations);
    de.max_evaluations = s.integer("max_evaluations", static_cast<int>(de.max_evaluations));
    de.tolerance = s.number("tolerance", de.tolerance);
    const int seed = s.integer("seed", static_cast<int>(de.seed));
    if (seed < 0) throw InputError(path, line_of(s.raw("seed")), s.key("seed"), "must be >= 0");
    de.seed = static_cast<std::uint64_t>(seed);
    de.archive_capacity = s.integer("archive", de.archive_capacity);
    if (s.has("hypervolume_reference")) {
      const YAML::Node r = s.sequence("hypervolume_reference", "numbers, one per objective");
      if (r.size() != c.objectives.size())
        throw InputError(path, line_of(r), s.key("hypervolume_reference"),
                         "expected " + std::to_string(c.objectives.size()) +
                             " numbers (one per objective, in the objectives' units)");
      for (const YAML::Node& v : r) {
        double value = 0.0;
        try {
          value = v.as<double>();
        } catch (const YAML::Exception&) {
          throw InputError(path, line_of(v), s.key("hypervolume_reference"), "expected a number");
        }
        if (!std::isfinite(value))
          throw InputError(path, line_of(v), s.key("hypervolume_reference"), "expected a finite number");
        c.hypervolume_reference.push_back(value);
      }
    }
    if (c.objectives.size() > 1 && de.max_generations == 0 && de.max_evaluations == 0)
      throw InputError(path, s.has("generations") ? line_of(s.raw("generations")) : s.line(),
                       s.key("generations"),
                       "several objectives need a generation limit or an evaluation budget "
                       "(the tolerance rule is single-objective)");
    if (const std::string error = de.validate(); !error.empty()) settings_error(s, error, kDeSettingKeys);
    const int population = opt::DifferentialEvolution::initial_population(de, c.variables.size());
    if (de.max_evaluations > 0 && de.max_evaluations < population)
      throw InputError(path, line_of(s.raw("max_evaluations")), s.key("max_evaluations"),
                       "must be at least the population (" + std::to_string(population) + ")");
  }

  if (top.has("refinement")) {
    const Section s = top.child("refinement");
    s.only({"enabled", "algorithm", "max_evaluations", "relative_tolerance", "initial_step"});
    opt::RefinementSettings& r = c.refinement;
    c.refine = s.boolean("enabled", c.refine);
    r.algorithm = s.choice("algorithm", r.algorithm, kLocalAlgorithms);
    if (multi && c.refine && r.algorithm == opt::LocalAlgorithm::kBobyqa)
      throw InputError(path, line_of(s.raw("algorithm")), s.key("algorithm"),
                       "bobyqa cannot hold the other objectives; several objectives are refined "
                       "by cobyla (auto)");
    r.max_evaluations = s.integer("max_evaluations", r.max_evaluations);
    r.relative_tolerance = s.number("relative_tolerance", r.relative_tolerance);
    r.initial_step = s.number("initial_step", r.initial_step);
    if (const std::string error = r.validate(); !error.empty()) settings_error(s, error, {});
  }

  if (top.has("evaluation")) {
    const Section s = top.child("evaluation");
    s.only({"threads", "max_out_of_polar_fraction"});
    c.threads = s.integer("threads", c.threads);
    if (c.threads < 0 || c.threads > 1024)
      throw InputError(path, line_of(s.raw("threads")), s.key("threads"),
                       "expected 0 (all hardware threads) to 1024");
    c.max_out_of_polar_fraction = s.number("max_out_of_polar_fraction", c.max_out_of_polar_fraction);
    if (!(c.max_out_of_polar_fraction >= 0.0 && c.max_out_of_polar_fraction <= 1.0))
      throw InputError(path, line_of(s.raw("max_out_of_polar_fraction")),
                       s.key("max_out_of_polar_fraction"), "expected a fraction in [0, 1]");
  }
  return c;
}

void write_run_config(const RunConfig& c, const std::string& design_file, const std::string& path) {
  YAML::Emitter e;
  e.SetDoublePrecision(17);
  e << YAML::BeginMap;
  e << YAML::Key << "design" << YAML::Value << design_file;
  if (!c.fixed.empty()) {  // already applied to the design written beside it: idempotent
    e << YAML::Key << "set" << YAML::Value << YAML::BeginMap;
    for (const auto& [field, value] : c.fixed) e << YAML::Key << field << YAML::Value << value;
    e << YAML::EndMap;
  }
  e << YAML::Key << "variables" << YAML::Value << YAML::BeginSeq;
  for (const study::DesignVariable& v : c.variables)
    e << YAML::Flow << YAML::BeginMap << YAML::Key << "path" << YAML::Value << v.path
      << YAML::Key << "min" << YAML::Value << v.lower << YAML::Key << "max" << YAML::Value
      << v.upper << YAML::Key << "integer" << YAML::Value << v.integer << YAML::EndMap;
  e << YAML::EndSeq;
  e << YAML::Key << "objectives" << YAML::Value << YAML::BeginSeq;
  for (const study::Objective& o : c.objectives)
    e << YAML::Flow << YAML::BeginMap << YAML::Key << "output" << YAML::Value << o.output
      << YAML::Key << "goal" << YAML::Value << (o.maximize ? "maximize" : "minimize")
      << YAML::EndMap;
  e << YAML::EndSeq;
  e << YAML::Key << "constraints" << YAML::Value << YAML::BeginSeq;
  for (const study::Constraint& k : c.constraints)
    e << YAML::Flow << YAML::BeginMap << YAML::Key << "output" << YAML::Value << k.output
      << YAML::Key << (k.is_lower_bound ? "min" : "max") << YAML::Value << k.bound << YAML::EndMap;
  e << YAML::EndSeq;
  const opt::DeSettings& d = c.optimizer;
  e << YAML::Key << "optimizer" << YAML::Value << YAML::BeginMap
    << YAML::Key << "algorithm" << YAML::Value << algorithm_name(d.algorithm);
  if (!opt::is_success_history(d.algorithm))
    e << YAML::Key << "strategy" << YAML::Value << strategy_name(d.strategy)
      << YAML::Key << "crossover" << YAML::Value << crossover_name(d.crossover)
      << YAML::Key << "F" << YAML::Value << d.f << YAML::Key << "CR" << YAML::Value << d.cr
      << YAML::Key << "self_adaptive" << YAML::Value << d.self_adaptive;
  e << YAML::Key << "population" << YAML::Value << d.population
    << YAML::Key << "generations" << YAML::Value << d.max_generations
    << YAML::Key << "max_evaluations" << YAML::Value << d.max_evaluations
    << YAML::Key << "tolerance" << YAML::Value << d.tolerance
    << YAML::Key << "seed" << YAML::Value << d.seed
    << YAML::Key << "archive" << YAML::Value << d.archive_capacity;
  if (!c.hypervolume_reference.empty()) {
    e << YAML::Key << "hypervolume_reference" << YAML::Value << YAML::Flow << YAML::BeginSeq;
    for (double v : c.hypervolume_reference) e << v;
    e << YAML::EndSeq;
  }
  e << YAML::EndMap;
  const opt::RefinementSettings& r = c.refinement;
  e << YAML::Key << "refinement" << YAML::Value << YAML::BeginMap
    << YAML::Key << "enabled" << YAML::Value << c.refine
    << YAML::Key << "algorithm" << YAML::Value << name_of(r.algorithm, kLocalAlgorithms)
    << YAML::Key << "max_evaluations" << YAML::Value << r.max_evaluations
    << YAML::Key << "relative_tolerance" << YAML::Value << r.relative_tolerance
    << YAML::Key << "initial_step" << YAML::Value << r.initial_step << YAML::EndMap;
  e << YAML::Key << "evaluation" << YAML::Value << YAML::BeginMap
    << YAML::Key << "threads" << YAML::Value << c.threads
    << YAML::Key << "max_out_of_polar_fraction" << YAML::Value << c.max_out_of_polar_fraction
    << YAML::EndMap;
  e << YAML::EndMap;
  write_file_atomically(path, std::string(e.c_str()) + "\n");
}

}  // namespace flapir::io
