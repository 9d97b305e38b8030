// The optimisation run loop and its files (see optimization_run.hpp).
//
// Crash safety: after each generation the log rows are appended and flushed, then the
// checkpoint (which records the logs' sizes) is replaced atomically. A run killed at any
// moment resumes from the last checkpoint, truncating rows written after it, so the resumed
// logs and results equal those of an uninterrupted run. Once a second (kDurableInterval), at
// the end and on SIGINT/SIGTERM, logs and checkpoint are also fsynced, so the loss of the
// machine costs at most the last second of generations; pareto.csv, best.yaml and status.yaml
// are rewritten then too. (Syncing every generation cost 13 % of the default run's time.)
#include "flapir/run/optimization_run.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <charconv>
#include <chrono>
#include <ctime>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "flapir/io/atomic_file.hpp"
#include "flapir/run/checkpoint.hpp"
#include "flapir/io/config_loader.hpp"
#include "flapir/io/input_error.hpp"
#include "flapir/opt/pareto.hpp"
#include "flapir/study/flapping_problem.hpp"
#include "flapir/io/number_text.hpp"

namespace flapir::run {

using io::Durability;
using io::InputError;
using io::RunConfig;
using io::load_run_config;
using io::read_file;
using io::sync_path;
using io::write_design;
using io::write_file_atomically;
using io::write_run_config;

namespace fs = std::filesystem;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kDurableInterval = 1.0;  // s between fsyncs of logs and checkpoint

std::string read_text(const fs::path& path) {
  std::optional<std::string> text = read_file(path.string());
  if (!text) throw InputError(path.string(), 0, "", "cannot read the file");
  return std::move(*text);
}

using io::detail::number_text;

std::string csv_text(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char ch : s) out += ch == '"' ? std::string("\"\"") : std::string(1, ch == '\n' ? ' ' : ch);
  return out + "\"";
}

// An append-only log whose rows reach the disk (fsync) before the checkpoint names its size.
class AppendLog {
 public:
  explicit AppendLog(const fs::path& path)
      : path_(path.string()), size_(static_cast<std::uint64_t>(fs::file_size(path))) {
    file_ = std::fopen(path_.c_str(), "ab");
    if (!file_) throw std::runtime_error("cannot open " + path_ + " for writing");
  }
  ~AppendLog() { std::fclose(file_); }
  AppendLog(const AppendLog&) = delete;
  AppendLog& operator=(const AppendLog&) = delete;

  void write(const std::string& text) {
    if (std::fwrite(text.data(), 1, text.size(), file_) != text.size())
      throw std::runtime_error("cannot write " + path_);
    size_ += text.size();
  }
  // Flushes (and fsyncs when `durable`); returns the file's size.
  std::uint64_t sync(bool durable) {
    if (std::fflush(file_) != 0 || (durable && ::fsync(fileno(file_)) != 0))
      throw std::runtime_error("cannot write " + path_);
    return size_;
  }

 private:
  std::string path_;
  std::uint64_t size_;  // the file's size: at opening plus what was written since
  std::FILE* file_;
};

// An exclusive lock on the run directory for the lifetime of the object.
class DirectoryLock {
 public:
  explicit DirectoryLock(const fs::path& dir) {
    const std::string path = (dir / ".lock").string();
    fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd_ < 0) throw std::runtime_error("cannot create " + path);
    if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
      ::close(fd_);
      throw std::runtime_error(dir.string() + " is in use by another flapir process");
    }
  }
  ~DirectoryLock() { ::close(fd_); }
  DirectoryLock(const DirectoryLock&) = delete;
  DirectoryLock& operator=(const DirectoryLock&) = delete;

 private:
  int fd_;
};

// The run in memory: config, problem, optimiser and the rows it writes.
class Run {
 public:
  explicit Run(const fs::path& dir)
      : dir_(dir),
        config_(load_run_config((dir / "run.yaml").string())),
        problem_(config_.base, config_.variables, config_.objectives, config_.constraints,
                 config_.max_out_of_polar_fraction) {}

  const RunConfig& config() const { return config_; }
  const study::FlappingProblem& problem() const { return problem_; }
  // The run file's optimiser settings with the limits the checkpoint holds (resume can extend).
  opt::DeSettings settings(const Checkpoint& c) const {
    opt::DeSettings s = config_.optimizer;
    s.max_generations = c.max_generations;
    s.max_evaluations = c.max_evaluations;
    return s;
  }
  std::string config_hash() const {
    return hash_text(read_text(dir_ / "run.yaml") + read_text(dir_ / "base_design.yaml"));
  }

  // Header of append_variables() + append_results(): ",<path>...,<output>...,constraint:<output>...".
  std::string design_columns_header() const {
    std::string h;
    for (const auto& v : config_.variables) h += "," + v.path;
    for (const auto& o : config_.objectives) h += "," + o.output;
    for (const auto& c : config_.constraints) h += ",constraint:" + c.output;
    return h;
  }
  std::string evaluations_header() const {
    return "generation,index" + design_columns_header() + ",feasible,violation,time_s,failure\n";
  }
  std::string fitness_header() const {
    std::string h = "generation,evaluations";
    for (const auto& o : config_.objectives) h += ",best:" + o.output;
    for (const auto& o : config_.objectives) h += ",mean:" + o.output + ",std:" + o.output;
    h += ",best_violation,feasible_fraction,failed_fraction,F_mean,CR_mean";
    if (config_.objectives.size() > 1) h += ",archive_size,hypervolume";
    return h + ",wall_time_s\n";
  }

  // Appends the objective and constraint columns in user units (NaN for a failed evaluation).
  void append_results(std::string& row, const opt::Evaluation& e) const {
    for (std::size_t k = 0; k < config_.objectives.size(); ++k) {
      row += ',';
      io::detail::append_number(row, problem_.objective_value(k, e));
    }
    for (std::size_t k = 0; k < config_.constraints.size(); ++k) {
      row += ',';
      io::detail::append_number(row, problem_.constraint_output(k, e));
    }
  }
  // Appends the design variables' columns.
  static void append_variables(std::string& row, const std::vector<double>& x) {
    for (double v : x) {
      row += ',';
      io::detail::append_number(row, v);
    }
  }

  std::string evaluation_rows(const std::string& generation, const opt::GenerationRecord& r) const {
    std::string out;
    for (std::size_t i = 0; i < r.x.size(); ++i) {
      const opt::Evaluation& e = r.evaluations[i];
      out += generation;
      out += ',';
      out += std::to_string(i);
      append_variables(out, r.x[i]);
      append_results(out, e);
      out += e.feasible() ? ",1," : ",0,";
      io::detail::append_number(out, e.ok ? e.violation() : kNaN);
      out += ',';
      io::detail::append_number(out, r.seconds[i]);
      out += ',';
      out += csv_text(e.failure);
      out += '\n';
    }
    return out;
  }

  // Feasible objective vectors (minimised) of the archive (several objectives).
  static std::vector<std::vector<double>> front(const opt::DeState& s) {
    std::vector<std::vector<double>> pts;
    for (const opt::Individual& ind : s.archive) pts.push_back(ind.evaluation.objectives);
    return pts;
  }

  // Fixes the hypervolume reference once feasible designs exist: the run file's, or the
  // worst feasible value of each objective plus 10 % of its range.
  void fix_reference(Checkpoint& c) const {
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
    if (pts.empty()) return;
    const auto [lo, hi] = opt::objective_range(pts);
    for (std::size_t k = 0; k < m; ++k) {
      const double margin =
          hi[k] > lo[k] ? 0.1 * (hi[k] - lo[k]) : 0.1 * std::max(std::abs(hi[k]), 1e-12);
      c.hypervolume_reference.push_back(hi[k] + margin);
    }
  }

  double hypervolume(const Checkpoint& c) const {
    if (config_.objectives.size() < 2) return kNaN;
    if (c.hypervolume_reference.empty()) return 0.0;
    return opt::hypervolume(front(c.state), c.hypervolume_reference);
  }

  // What fitness.csv and the progress line report of a generation, in user units.
  struct GenerationStats {
    std::vector<double> best;       // per objective; NaN when nothing is feasible
    std::vector<double> mean, std;  // per objective, over the evaluated population
    double best_violation = 0.0, feasible = 0.0, failed = 0.0, f_mean = 0.0, cr_mean = 0.0;
    double hypervolume = kNaN;      // several objectives
  };

  // Best: the best member by the feasibility rules (one objective) or the best archived value
  // of each objective (several).
  GenerationStats statistics(const Checkpoint& c, std::size_t best) const {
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

  std::string fitness_row(const Checkpoint& c, const GenerationStats& g) const {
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


  // The designs shown as the result: the single best (refined when that improved it), or the
  // archive. Returns the index of the chosen one (best.yaml).
  std::vector<opt::Individual> results(const Checkpoint& c, std::size_t best,
                                       std::size_t* chosen) const {
    *chosen = 0;
    if (config_.objectives.size() == 1) {
      if (c.refinement && c.refinement->improved)
        return {{c.refinement->x, c.refinement->best, 0.0, 0.0}};
      return {c.state.population[best]};
    }
    if (c.state.archive.empty()) return {c.state.population[best]};
    *chosen = opt::compromise_point(front(c.state));
    return c.state.archive;
  }

  void write_results(const Checkpoint& c, std::size_t best, const std::string& state) const {
    std::size_t chosen = 0;
    const std::vector<opt::Individual> designs = results(c, best, &chosen);
    std::string csv = "chosen" + design_columns_header() + ",feasible\n";
    for (std::size_t i = 0; i < designs.size(); ++i) {
      csv += i == chosen ? "1" : "0";
      append_variables(csv, designs[i].x);
      append_results(csv, designs[i].evaluation);
      csv += designs[i].evaluation.feasible() ? ",1\n" : ",0\n";
    }
    write_file_atomically((dir_ / "pareto.csv").string(), csv);
    write_design(problem_.design_at(designs[chosen].x), (dir_ / "best.yaml").string());
    write_status(c, designs[chosen], state);
  }

  void write_status(const Checkpoint& c, const opt::Individual& best,
                    const std::string& state) const {
    std::ostringstream os;
    os << "# FlapIR optimisation run status (written after every generation).\n"
       << "state: " << state << "\n"
       << "stop_reason: " << (c.state.stop_reason.empty() ? "~" : c.state.stop_reason) << "\n"
       << "generation: " << c.state.generation << "\n"
       << "max_generations: " << c.max_generations << "\n"
       << "evaluations: " << c.state.evaluations << "\n"
       << "max_evaluations: " << c.max_evaluations << "\n"
       << "sessions: " << c.sessions << "\n"
       << "wall_time_s: " << number_text(c.wall_time_s) << "\n"
       << "evaluations_per_second: " << number_text(static_cast<double>(c.state.evaluations) / std::max(c.wall_time_s, 1e-9))
       << "\n"
       << "seed: " << config_.optimizer.seed << "\n";
    if (config_.objectives.size() > 1) os << "hypervolume: " << number_text(hypervolume(c)) << "\n";
    os << "best:\n  feasible: " << (best.evaluation.feasible() ? "true" : "false") << "\n";
    if (!best.evaluation.ok) os << "  failure: \"" << best.evaluation.failure << "\"\n";
    os << "  variables:\n";
    for (std::size_t i = 0; i < config_.variables.size(); ++i)
      os << "    " << config_.variables[i].path << ": " << number_text(best.x[i]) << "\n";
    os << "  objectives:\n";
    for (std::size_t k = 0; k < config_.objectives.size(); ++k)
      os << "    " << config_.objectives[k].output << ": "
         << number_text(problem_.objective_value(k, best.evaluation))
         << "\n";
    if (!config_.constraints.empty()) {
      os << "  constraints:\n";
      for (std::size_t k = 0; k < config_.constraints.size(); ++k)
        os << "    " << config_.constraints[k].output << ": "
           << number_text(problem_.constraint_output(k, best.evaluation))
           << "\n";
    }
    if (c.refinement) {
      const opt::RefinementResult& r = *c.refinement;
      const auto value = [&](const opt::Evaluation& e) { return problem_.objective_value(0, e); };
      os << "refinement:\n  algorithm: " << r.algorithm << "\n  evaluations: " << r.evaluations
         << "\n  result: " << r.nlopt_result << "\n  improved: " << (r.improved ? "true" : "false")
         << "\n  start_objective: " << number_text(value(r.start))
         << "\n  refined_objective: " << number_text(value(r.best))
         << "\n  gain: " << number_text(value(r.best) - value(r.start)) << "\n";
    }
    write_file_atomically((dir_ / "status.yaml").string(), os.str());
  }

 private:
  fs::path dir_;
  RunConfig config_;
  study::FlappingProblem problem_;
};

}  // namespace

void create_run_directory(const std::string& run_file, const std::string& run_dir,
                          bool overwrite) {
  const RunConfig config = load_run_config(run_file);
  const fs::path dir(run_dir);
  if (fs::exists(dir)) {
    if (!fs::is_directory(dir))
      throw InputError(run_dir, 0, "", "exists and is not a directory");
    if (!fs::is_empty(dir)) {
      if (!overwrite)
        throw InputError(run_dir, 0, "",
                         "the run directory exists; resume it with 'flapir resume " + run_dir +
                             "', choose another with -o, or pass --overwrite to replace it");
      for (const auto& entry : fs::directory_iterator(dir)) fs::remove_all(entry.path());
    }
  }
  fs::create_directories(dir);
  const DirectoryLock lock(dir);
  write_design(config.base, (dir / "base_design.yaml").string());
  write_run_config(config, "base_design.yaml", (dir / "run.yaml").string());
  const std::time_t now = std::time(nullptr);
  char when[32];
  std::strftime(when, sizeof when, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
  write_file_atomically((dir / "launch.yaml").string(),
                        "# How this run was launched (flapir optimize).\nrun_file: \"" +
                            fs::absolute(run_file).lexically_normal().string() +
                            "\"\ndesign_file: \"" + config.design_file + "\"\nlaunched: " + when + "\n");
}

RunSnapshot read_run(const std::string& run_dir) {
  const fs::path dir(run_dir);
  if (!fs::is_directory(dir) || !fs::exists(dir / "run.yaml"))
    throw InputError(run_dir, 0, "", "not a FlapIR run directory (no run.yaml)");
  if (!fs::exists(dir / "checkpoint"))
    throw InputError(run_dir, 0, "", "the run has no checkpoint yet (its first generation is still running)");
  const Run run(dir);
  RunSnapshot s;
  s.config = run.config();
  s.problem = std::make_shared<const study::FlappingProblem>(run.problem());
  s.checkpoint = read_checkpoint((dir / "checkpoint").string());
  const opt::DifferentialEvolution de(*s.problem, run.settings(s.checkpoint));
  s.designs = run.results(s.checkpoint, de.best_index(s.checkpoint.state), &s.chosen);
  // State: status.yaml's, except that a "running" run nobody holds was killed.
  std::istringstream status(read_file((dir / "status.yaml").string()).value_or(""));
  for (std::string line; std::getline(status, line);)
    if (line.rfind("state: ", 0) == 0) s.state = line.substr(7);
  if (s.state.empty() || s.state == "running") {
    try {
      const DirectoryLock probe(dir);
      s.state = "stopped";
    } catch (const std::runtime_error&) {
      s.state = "running";
    }
  }
  s.design_file = s.config.design_file;
  std::istringstream launch(read_file((dir / "launch.yaml").string()).value_or(""));
  for (std::string line; std::getline(launch, line);) {
    const auto value = [&](std::size_t from) {
      std::string v = line.substr(from);
      if (v.size() >= 2 && v.front() == '"') v = v.substr(1, v.size() - 2);
      return v;
    };
    if (line.rfind("run_file: ", 0) == 0) s.run_file = value(10);
    if (line.rfind("design_file: ", 0) == 0) s.design_file = value(13);
    if (line.rfind("launched: ", 0) == 0) s.launched = value(10);
  }
  return s;
}

RunOutcome run_optimization(const std::string& run_dir, const RunOptions& options,
                            int extra_generations, bool use_previous_checkpoint) {
  const fs::path dir(run_dir);
  if (!fs::is_directory(dir) || !fs::exists(dir / "run.yaml"))
    throw InputError(run_dir, 0, "", "not a FlapIR run directory (no run.yaml)");
  const DirectoryLock lock(dir);
  const auto started = std::chrono::steady_clock::now();
  const auto say = [&](const std::string& m) {
    if (options.on_message) options.on_message(m);
  };

  Run run(dir);
  const RunConfig& cfg = run.config();
  const fs::path checkpoint_path = dir / (use_previous_checkpoint ? "checkpoint.prev" : "checkpoint");
  const fs::path fitness_path = dir / "fitness.csv", evaluations_path = dir / "evaluations.csv";

  Checkpoint ck;
  const bool resuming = fs::exists(checkpoint_path);
  if (use_previous_checkpoint && !resuming)
    throw InputError(checkpoint_path.string(), 0, "", "no previous checkpoint to resume from");
  if (resuming) {
    try {
      ck = read_checkpoint(checkpoint_path.string());
    } catch (const InputError& e) {
      if (use_previous_checkpoint || !fs::exists(dir / "checkpoint.prev")) throw;
      int previous = -1;
      try {
        previous = read_checkpoint((dir / "checkpoint.prev").string()).state.generation;
      } catch (const InputError&) {
        throw e;  // both damaged: nothing to offer
      }
      throw InputError(e.file(), e.line(), e.key(),
                       e.message() + "; the previous checkpoint (generation " +
                           std::to_string(previous) +
                           ") is intact: resume from it with --use-previous-checkpoint");
    }
    if (ck.config_hash != run.config_hash())
      throw InputError((dir / "run.yaml").string(), 0, "",
                       "run.yaml or base_design.yaml changed since the checkpoint was written; "
                       "start a new run with flapir optimize instead");
    for (const auto& [path, size] : {std::pair{fitness_path, ck.fitness_log_bytes},
                                     std::pair{evaluations_path, ck.evaluations_log_bytes}}) {
      if (!fs::exists(path) || fs::file_size(path) < size)
        throw InputError(path.string(), 0, "",
                         "the log is shorter than the checkpoint records (" +
                             std::to_string(size) + " bytes): it was truncated or replaced");
      fs::resize_file(path, size);  // drop rows written after the checkpoint
    }
    const bool refined = ck.refinement.has_value() || !cfg.refine;
    if (extra_generations == 0 && !ck.state.stop_reason.empty() && refined) {
      say("the run finished (" + ck.state.stop_reason + " after generation " +
          std::to_string(ck.state.generation) +
          "); nothing to do: flapir resume RUN_DIR --generations N extends it");
      return RunOutcome::kAlreadyFinished;
    }
    ++ck.sessions;
    if (extra_generations > 0) {
      ck.max_generations = std::max(ck.max_generations, ck.state.generation) + extra_generations;
      if (ck.max_evaluations > 0)
        ck.max_evaluations += static_cast<long long>(extra_generations) *
                              static_cast<long long>(ck.state.population.size());
      ck.state.stop_reason.clear();
      ck.refinement.reset();
    }
    say("resuming at generation " + std::to_string(ck.state.generation) + " (" +
        std::to_string(ck.state.evaluations) + " evaluations)");
  } else {
    ck.config_hash = run.config_hash();
    ck.max_generations = cfg.optimizer.max_generations;
    ck.max_evaluations = cfg.optimizer.max_evaluations;
    write_file_atomically(fitness_path.string(), run.fitness_header());
    write_file_atomically(evaluations_path.string(), run.evaluations_header());
  }

  const opt::DifferentialEvolution de(run.problem(), run.settings(ck));
  const int threads = options.threads > 0 ? options.threads
                      : cfg.threads > 0   ? cfg.threads
                                          : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const opt::BatchEvaluator evaluator(run.problem(), threads);
  if (resuming && ck.state.stop_reason.empty()) ck.state.stop_reason = de.stop_reason(ck.state);

  AppendLog fitness(fitness_path), evaluations(evaluations_path);
  const double wall_before = ck.wall_time_s;
  long long session_evaluations = 0;
  const auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  };
  double last_durable = -1e300;
  // Logs, checkpoint and (at durable points) results after a generation.
  const auto commit = [&](const opt::GenerationRecord& record) {
    const double now = elapsed();
    ck.wall_time_s = wall_before + now;
    run.fix_reference(ck);
    const std::size_t best = de.best_index(ck.state);
    const bool durable = now - last_durable >= kDurableInterval || !ck.state.stop_reason.empty();
    evaluations.write(run.evaluation_rows(std::to_string(ck.state.generation), record));
    const auto stats = run.statistics(ck, best);
    fitness.write(run.fitness_row(ck, stats));
    ck.evaluations_log_bytes = evaluations.sync(durable);
    ck.fitness_log_bytes = fitness.sync(durable);
    write_checkpoint(ck, (dir / "checkpoint").string(),
                     durable ? Durability::kSynced : Durability::kUnsynced);
    if (durable) {
      run.write_results(ck, best, "running");
      last_durable = now;
    }
    session_evaluations += static_cast<long long>(record.x.size());
    if (options.on_generation) {
      RunProgress p;
      p.generation = ck.state.generation;
      p.max_generations = ck.max_generations;
      p.evaluations = ck.state.evaluations;
      p.max_evaluations = ck.max_evaluations;
      p.objective = cfg.objectives[0].output;
      p.best = stats.best[0];
      p.feasible_fraction = stats.feasible;
      p.hypervolume = stats.hypervolume;
      const double t = elapsed();
      p.evaluations_per_second = static_cast<double>(session_evaluations) / std::max(t, 1e-9);
      const double rate = std::max(p.evaluations_per_second, 1e-9);
      const double per_generation = static_cast<double>(ck.state.population.size()) / rate;
      // The nearer of the limits set (NaN when none is: a tolerance stop cannot be foreseen).
      p.seconds_left = kNaN;
      if (ck.max_generations > 0)
        p.seconds_left = (ck.max_generations - ck.state.generation) * per_generation;
      if (ck.max_evaluations > 0)
        p.seconds_left = std::fmin(p.seconds_left,
                                   static_cast<double>(ck.max_evaluations - ck.state.evaluations) / rate);
      options.on_generation(p);
    }
  };
  const auto stop_requested = [&] {
    return options.stop_requested && options.stop_requested->load() != 0;
  };

  if (!resuming) {
    opt::GenerationRecord record;
    ck.state = de.initialise(evaluator, &record);
    commit(record);
  }
  while (ck.state.stop_reason.empty()) {
    if (stop_requested()) {
      evaluations.sync(true);
      fitness.sync(true);
      sync_path((dir / "checkpoint").string());
      sync_path(dir.string());  // the checkpoint links
      run.write_results(ck, de.best_index(ck.state), "interrupted");
      say("stopped at generation " + std::to_string(ck.state.generation) +
          "; continue with: flapir resume " + run_dir);
      return RunOutcome::kInterrupted;
    }
    opt::GenerationRecord record;
    de.step(ck.state, evaluator, &record);
    commit(record);
  }

  const std::size_t best = de.best_index(ck.state);
  if (cfg.refine && !ck.refinement) {
    const opt::Individual& b = ck.state.population[best];
    say("refining the best design with NLopt (" + std::to_string(cfg.refinement.max_evaluations) +
        " evaluations at most)");
    ck.refinement = opt::refine(run.problem(), b.x, b.evaluation, cfg.refinement);
    const opt::RefinementResult& r = *ck.refinement;
    const auto objective = [&](const opt::Evaluation& e) {
      return number_text(run.problem().objective_value(0, e));
    };
    say("refinement (" + r.algorithm + ", " + std::to_string(r.evaluations) + " evaluations, " +
        r.nlopt_result + "): " + cfg.objectives[0].output + " " + objective(r.start) + " -> " +
        objective(r.best) + (r.improved ? "" : " (no gain: the DE's best stands)"));
    ck.wall_time_s = wall_before + elapsed();
    // Refinement evaluations are logged under the generation number "refine".
    evaluations.write(run.evaluation_rows("refine", ck.refinement->trace));
    ck.evaluations_log_bytes = evaluations.sync(true);
    write_checkpoint(ck, (dir / "checkpoint").string());
  }
  run.write_results(ck, best, "finished");
  say("finished: " + ck.state.stop_reason + " after generation " +
      std::to_string(ck.state.generation) + ", " + std::to_string(ck.state.evaluations) +
      " evaluations");
  return RunOutcome::kFinished;
}

}  // namespace flapir::run
