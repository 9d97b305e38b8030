// The run directory's files besides the checkpoint (see run_files.hpp).
#include "run_files.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>

#include "flapir/io/atomic_file.hpp"
#include "flapir/io/config_loader.hpp"
#include "flapir/io/input_error.hpp"
#include "flapir/io/number_text.hpp"
#include "flapir/opt/pareto.hpp"

namespace flapir::run::detail {

namespace fs = std::filesystem;
using io::detail::append_number;
using io::detail::number_text;

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Feasible objective vectors (minimised) of the archive (several objectives).
std::vector<std::vector<double>> front(const opt::DeState& s) {
  std::vector<std::vector<double>> pts;
  for (const opt::Individual& ind : s.archive) pts.push_back(ind.evaluation.objectives);
  return pts;
}

void append_variables(std::string& row, const std::vector<double>& x) {
  for (double v : x) {
    row += ',';
    append_number(row, v);
  }
}
}  // namespace

std::string csv_text(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string out = "\"";
  for (char ch : s) {
    if (ch == '"') out += "\"\"";
    else out += (ch == '\n' || ch == '\r') ? ' ' : ch;
  }
  return out + "\"";
}

AppendLog::AppendLog(const fs::path& path)
    : path_(path.string()), size_(static_cast<std::uint64_t>(fs::file_size(path))) {
  file_ = std::fopen(path_.c_str(), "ab");
  if (!file_) fail();
}

AppendLog::~AppendLog() { std::fclose(file_); }

void AppendLog::fail() const {
  throw std::runtime_error("cannot write " + path_ + ": " + std::strerror(errno));
}

void AppendLog::write(const std::string& text) {
  if (std::fwrite(text.data(), 1, text.size(), file_) != text.size()) fail();
  size_ += text.size();
}

std::uint64_t AppendLog::sync(bool durable) {
  if (std::fflush(file_) != 0 || (durable && ::fsync(fileno(file_)) != 0)) fail();
  return size_;
}

DirectoryLock::DirectoryLock(const fs::path& dir) {
  const std::string path = (dir / ".lock").string();
  fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) throw std::runtime_error("cannot create " + path + ": " + std::strerror(errno));
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    ::close(fd_);
    throw std::runtime_error(dir.string() + " is in use by another flapir process");
  }
}

DirectoryLock::~DirectoryLock() {
  if (fd_ >= 0) ::close(fd_);
}

DirectoryLock::DirectoryLock(DirectoryLock&& other) noexcept : fd_(other.fd_) { other.fd_ = -1; }

bool DirectoryLock::held(const fs::path& dir) {
  const std::string path = (dir / ".lock").string();
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return false;
  const bool locked = ::flock(fd, LOCK_EX | LOCK_NB) != 0;
  ::close(fd);
  return locked;
}

namespace {
// hash_text of the run directory's run.yaml + base_design.yaml.
std::string hash_run_files(const fs::path& dir) {
  std::string text;
  for (const char* name : {"run.yaml", "base_design.yaml"}) {
    const std::optional<std::string> part = io::read_file((dir / name).string());
    if (!part) throw io::InputError((dir / name).string(), 0, "", "cannot read the file");
    text += *part;
  }
  return hash_text(text);
}
}  // namespace

RunFiles::RunFiles(const fs::path& dir)
    : dir_(dir),
      config_(io::load_run_config((dir / "run.yaml").string())),
      problem_(io::make_problem(config_)),
      config_hash_(hash_run_files(dir)) {}

opt::DeSettings RunFiles::settings(const Checkpoint& c) const {
  opt::DeSettings s = config_.optimizer;
  // The optimiser the run started with: the checkpoint's. One that does not say (formats 1
  // and 2) was written before L-SHADE-NLPSR existed, when a run file's default was L-SHADE.
  if (!c.algorithm.empty())
    s.algorithm = *io::algorithm_of_name(c.algorithm);
  else if (s.algorithm == opt::Algorithm::kLshadeNlpsr)
    s.algorithm = opt::Algorithm::kLshade;
  // The initial population is the run file's, whatever a resume did to the budget (L-SHADE's
  // and jSO's automatic size depends on it).
  s.population = opt::DifferentialEvolution::initial_population(s, config_.variables.size());
  s.max_generations = c.max_generations;
  s.max_evaluations = c.max_evaluations;
  return s;
}

// ",<path>...,<output>...,constraint:<output>...": the columns of append_variables() +
// append_results().
std::string RunFiles::design_columns_header() const {
  std::string h;
  for (const auto& v : config_.variables) h += "," + csv_text(v.path);
  for (const auto& o : config_.objectives) h += "," + o.output;
  for (const auto& c : config_.constraints) h += ",constraint:" + c.output;
  return h;
}

std::string RunFiles::evaluations_header() const {
  return "generation,stage,index" + design_columns_header() + ",feasible,violation,time_s,failure\n";
}

std::string RunFiles::fitness_header() const {
  std::string h = "generation,evaluations";
  for (const auto& o : config_.objectives) h += ",best:" + o.output;
  for (const auto& o : config_.objectives) h += ",mean:" + o.output + ",std:" + o.output;
  h += ",best_violation,feasible_fraction,failed_fraction,F_mean,CR_mean";
  if (config_.objectives.size() > 1) h += ",archive_size,hypervolume";
  return h + ",wall_time_s\n";
}

// Appends the objective and constraint columns in user units (NaN for a failed evaluation).
void RunFiles::append_results(std::string& row, const opt::Evaluation& e) const {
  for (std::size_t k = 0; k < config_.objectives.size(); ++k) {
    row += ',';
    append_number(row, problem_.objective_value(k, e));
  }
  for (std::size_t k = 0; k < config_.constraints.size(); ++k) {
    row += ',';
    append_number(row, problem_.constraint_output(k, e));
  }
}

std::string RunFiles::evaluation_rows(int generation, const char* stage,
                                      const opt::GenerationRecord& r) const {
  std::string out;
  const std::string prefix = std::to_string(generation) + ',' + stage + ',';
  for (std::size_t i = 0; i < r.x.size(); ++i) {
    const opt::Evaluation& e = r.evaluations[i];
    out += prefix;
    out += std::to_string(i);
    append_variables(out, r.x[i]);
    append_results(out, e);
    out += e.feasible() ? ",1," : ",0,";
    append_number(out, e.ok ? e.violation() : kNaN);
    out += ',';
    append_number(out, r.seconds[i]);
    out += ',';
    out += csv_text(e.failure);
    out += '\n';
  }
  return out;
}

void RunFiles::fix_reference(Checkpoint& c) const {
  const std::size_t m = config_.objectives.size();
  if (m < 2 || !c.hypervolume_reference.empty()) return;
  if (!config_.hypervolume_reference.empty()) {
    for (std::size_t k = 0; k < m; ++k)
      c.hypervolume_reference.push_back(config_.objectives[k].maximize
                                            ? -config_.hypervolume_reference[k]
                                            : config_.hypervolume_reference[k]);
    return;
  }
  const auto pts = front(c.state);
  if (!pts.empty()) c.hypervolume_reference = opt::reference_beyond(pts);
}

double RunFiles::hypervolume(const Checkpoint& c) const {
  if (config_.objectives.size() < 2) return kNaN;
  if (c.hypervolume_reference.empty()) return 0.0;
  return opt::hypervolume(front(c.state), c.hypervolume_reference);
}

GenerationStats RunFiles::statistics(const Checkpoint& c, std::size_t best) const {
  const opt::DeState& s = c.state;
  const std::size_t m = config_.objectives.size();
  GenerationStats g;
  for (std::size_t k = 0; k < m; ++k) {
    double b = kNaN;
    if (m == 1) {
      const opt::Evaluation& e = s.population[best].evaluation;
      if (e.feasible()) b = e.objectives[0];
    } else {
      for (const opt::Individual& ind : s.archive) {
        const double v = ind.evaluation.objectives[k];
        if (std::isnan(b) || v < b) b = v;
      }
    }
    g.best.push_back(std::isnan(b) ? b : problem_.objective_value(k, b));
    double sum = 0.0, sq = 0.0;
    int n = 0;
    for (const opt::Individual& ind : s.population) {
      if (!ind.evaluation.ok) continue;
      const double v = problem_.objective_value(k, ind.evaluation.objectives[k]);
      sum += v;
      sq += v * v;
      ++n;
    }
    const double mean = n > 0 ? sum / n : kNaN;
    const double var = n > 1 ? std::max(0.0, (sq - n * mean * mean) / (n - 1)) : kNaN;
    g.mean.push_back(mean);
    g.std.push_back(std::sqrt(var));
  }
  const double pop = static_cast<double>(s.population.size());
  int feasible = 0, failed = 0;
  double f_sum = 0.0, cr_sum = 0.0;
  for (const opt::Individual& ind : s.population) {
    feasible += ind.evaluation.feasible() ? 1 : 0;
    failed += ind.evaluation.ok ? 0 : 1;
    f_sum += ind.f;
    cr_sum += ind.cr;
  }
  g.feasible = feasible / pop;
  g.failed = failed / pop;
  g.f_mean = f_sum / pop;
  g.cr_mean = cr_sum / pop;
  const opt::Evaluation& be = s.population[best].evaluation;
  g.best_violation = be.ok ? be.violation() : kNaN;
  g.hypervolume = hypervolume(c);
  return g;
}

std::string RunFiles::fitness_row(const Checkpoint& c, const GenerationStats& g) const {
  const opt::DeState& s = c.state;
  std::string row = std::to_string(s.generation) + "," + std::to_string(s.evaluations);
  for (double b : g.best) row += "," + number_text(b);
  for (std::size_t k = 0; k < g.mean.size(); ++k)
    row += "," + number_text(g.mean[k]) + "," + number_text(g.std[k]);
  row += "," + number_text(g.best_violation) + "," + number_text(g.feasible) + "," +
         number_text(g.failed) + "," + number_text(g.f_mean) + "," + number_text(g.cr_mean);
  if (g.best.size() > 1) row += "," + std::to_string(s.archive.size()) + "," + number_text(g.hypervolume);
  return row + "," + number_text(c.wall_time_s) + "\n";
}

std::vector<opt::Individual> RunFiles::results(const Checkpoint& c, std::size_t best,
                                               std::size_t* chosen,
                                               const opt::RefinementResult* refinement) const {
  *chosen = 0;
  if (!refinement && c.refinement) refinement = &*c.refinement;
  if (config_.objectives.size() == 1) {
    if (refinement && refinement->improved) return {{refinement->x, refinement->best, 0.0, 0.0}};
    return {c.state.population[best]};
  }
  if (c.state.archive.empty()) return {c.state.population[best]};
  if (refinement && refinement->improved) {
    // The refined design dominates the compromise point it started from (the other objectives
    // held): it joins the front, which loses the designs it dominates, and is the chosen one.
    std::vector<opt::Individual> designs;
    for (const opt::Individual& d : c.state.archive)
      if (!opt::dominates(refinement->best, d.evaluation)) designs.push_back(d);
    designs.push_back({refinement->x, refinement->best, 0.0, 0.0});
    *chosen = designs.size() - 1;
    return designs;
  }
  *chosen = opt::compromise_point(front(c.state));
  return c.state.archive;
}

void RunFiles::write_results(const Checkpoint& c, std::size_t best, const std::string& state,
                             const std::string& failure,
                             const opt::RefinementResult* refinement) const {
  if (!refinement && c.refinement) refinement = &*c.refinement;
  std::size_t chosen = 0;
  const std::vector<opt::Individual> designs = results(c, best, &chosen, refinement);
  std::string csv = "chosen" + design_columns_header() + ",feasible\n";
  for (std::size_t i = 0; i < designs.size(); ++i) {
    csv += i == chosen ? "1" : "0";
    append_variables(csv, designs[i].x);
    append_results(csv, designs[i].evaluation);
    csv += designs[i].evaluation.feasible() ? ",1\n" : ",0\n";
  }
  io::write_file_atomically((dir_ / "pareto.csv").string(), csv);
  io::write_design(problem_.design_at(designs[chosen].x), (dir_ / "best.yaml").string());
  write_status(c, designs[chosen], state, failure, refinement);
}

void RunFiles::write_status(const Checkpoint& c, const opt::Individual& best,
                            const std::string& state, const std::string& failure,
                            const opt::RefinementResult* refinement) const {
  YAML::Emitter e;
  const auto number = [&](const char* key, double v) { e << YAML::Key << key << YAML::Value << number_text(v); };
  const auto text = [&](const char* key, const std::string& v) {
    e << YAML::Key << key << YAML::Value;
    if (v.empty()) e << YAML::Null;
    else e << v;
  };
  e << YAML::Comment("FlapIR optimisation run status: rewritten at least once a second while "
                     "running, and at every stop. The checkpoint is the run's state.");
  e << YAML::BeginMap;
  text("state", state);
  text("stop_reason", c.state.stop_reason);
  if (state == "failed") text("failure", failure);
  e << YAML::Key << "generation" << YAML::Value << c.state.generation;
  e << YAML::Key << "max_generations" << YAML::Value << c.max_generations;
  e << YAML::Key << "evaluations" << YAML::Value << c.state.evaluations;
  e << YAML::Key << "max_evaluations" << YAML::Value << c.max_evaluations;
  e << YAML::Key << "sessions" << YAML::Value << c.sessions;
  number("wall_time_s", c.wall_time_s);
  number("evaluations_per_second",
         static_cast<double>(c.state.evaluations) / std::max(c.wall_time_s, 1e-9));
  e << YAML::Key << "seed" << YAML::Value << config_.optimizer.seed;
  if (config_.objectives.size() > 1) number("hypervolume", hypervolume(c));
  e << YAML::Key << "best" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "feasible" << YAML::Value << best.evaluation.feasible();
  if (!best.evaluation.ok) text("failure", best.evaluation.failure);
  e << YAML::Key << "variables" << YAML::Value << YAML::BeginMap;
  for (std::size_t i = 0; i < config_.variables.size(); ++i)
    number(config_.variables[i].path.c_str(), best.x[i]);
  e << YAML::EndMap << YAML::Key << "objectives" << YAML::Value << YAML::BeginMap;
  for (std::size_t k = 0; k < config_.objectives.size(); ++k)
    number(config_.objectives[k].output.c_str(), problem_.objective_value(k, best.evaluation));
  e << YAML::EndMap;
  if (!config_.constraints.empty()) {
    e << YAML::Key << "constraints" << YAML::Value << YAML::BeginMap;
    for (std::size_t k = 0; k < config_.constraints.size(); ++k)
      number(config_.constraints[k].output.c_str(), problem_.constraint_output(k, best.evaluation));
    e << YAML::EndMap;
  }
  e << YAML::EndMap;
  if (refinement) {
    const opt::RefinementResult& r = *refinement;
    const auto value = [&](const opt::Evaluation& ev) { return problem_.objective_value(0, ev); };
    e << YAML::Key << "refinement" << YAML::Value << YAML::BeginMap;
    text("algorithm", r.algorithm);
    e << YAML::Key << "evaluations" << YAML::Value << r.evaluations;
    text("result", r.nlopt_result);
    e << YAML::Key << "interrupted" << YAML::Value << r.interrupted;
    e << YAML::Key << "improved" << YAML::Value << r.improved;
    number("start_objective", value(r.start));
    number("refined_objective", value(r.best));
    number("gain", value(r.best) - value(r.start));
    e << YAML::EndMap;
  }
  e << YAML::EndMap;
  io::write_file_atomically((dir_ / "status.yaml").string(), std::string(e.c_str()) + "\n");
}

}  // namespace flapir::run::detail
