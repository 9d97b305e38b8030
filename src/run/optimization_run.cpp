// The optimisation run loop (see optimization_run.hpp): launch or resume, commit a
// generation, refine, finish; each a step of Session.
//
// Crash safety: after each generation the log rows are appended and flushed, then the
// checkpoint (which records the logs' sizes) is replaced atomically. A run killed at any
// moment resumes from the last checkpoint, truncating rows written after it, so the resumed
// logs and results equal those of an uninterrupted run. Once a second (kDurableInterval), at
// the end and on SIGINT/SIGTERM, logs and checkpoint are also fsynced, so the loss of the
// machine costs at most the last second of generations; pareto.csv, best.yaml and status.yaml
// are rewritten then too. (Syncing every generation cost 13 % of the default run's time.)
//
// A generation's progress is reported as it ends (on rank 0 of a cluster run, by the writer
// once the next batch is dispatched); its files are written on a thread of their
// own (BackgroundTask, SCHED_BATCH: woken, it waits for its turn on the core instead of taking
// it from the thread that woke it) while the next generation evaluates, from a copy of the
// checkpoint taken when the generation ended (assigned over the previous one, so its vectors'
// memory is reused): one generation in flight, its writing waited for before the next one's
// starts, before the refinement, at a stop and at the end. A writing that fails ends the run
// when it is waited for, with the checkpoint of the generation before it on disk. (Written in
// line, a generation's files cost rank 0 of a cluster run 12 us per design while every rank
// waited.)
#include "flapir/run/optimization_run.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <set>
#include <stdexcept>
#include <thread>

#include "flapir/io/atomic_file.hpp"
#include "flapir/io/config_loader.hpp"
#include "flapir/io/input_error.hpp"
#include "flapir/io/number_text.hpp"
#include "flapir/io/version.hpp"
#include "background_task.hpp"
#include "run_files.hpp"

namespace flapir::run {

namespace fs = std::filesystem;
using detail::AppendLog;
using detail::BackgroundTask;
using detail::DirectoryLock;
using detail::GenerationStats;
using detail::RunFiles;
using io::InputError;
using io::detail::number_text;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kDurableInterval = 1.0;  // s between fsyncs of logs and checkpoint

// Whether `name` is an entry FlapIR writes into a run directory (what --overwrite may delete):
// its files, checkpoint files and links, the temporary files of atomic writes, report/ and
// the main job's best/.
bool run_directory_entry(const std::string& name) {
  static const std::set<std::string> names = {
      "run.yaml",    "base_design.yaml", "launch.yaml",     "status.yaml", "best.yaml",
      "pareto.csv",  "fitness.csv",      "evaluations.csv", "checkpoint",  ".lock",
      "report",      "best"};
  const std::string base = name.substr(0, name.find(".tmp."));
  return names.count(base) > 0 || base.rfind("checkpoint.", 0) == 0;
}

// Refuses (InputError) to replace `dir` with --overwrite unless it is a FlapIR run directory
// (it has run.yaml) holding nothing but what FlapIR writes there (run_directory_entry).
void require_replaceable(const fs::path& dir) {
  if (!fs::exists(dir / "run.yaml"))
    throw InputError(dir.string(), 0, "",
                     "is not a FlapIR run directory (no run.yaml): --overwrite deletes only "
                     "run directories; choose another with -o");
  std::vector<std::string> foreign;
  for (const auto& entry : fs::directory_iterator(dir))
    if (!run_directory_entry(entry.path().filename().string()))
      foreign.push_back(entry.path().filename().string());
  if (!foreign.empty()) {
    std::sort(foreign.begin(), foreign.end());
    std::string list;
    for (const std::string& f : foreign) list += (list.empty() ? "" : ", ") + f;
    throw InputError(dir.string(), 0, "",
                     "holds files FlapIR does not write (" + list +
                         "): not deleting anything; move them or choose another directory with -o");
  }
}

// Deletes everything in the run directory `dir` but its lock file (the caller holds the lock).
void remove_run_files(const fs::path& dir) {
  for (const auto& entry : fs::directory_iterator(dir))
    if (entry.path().filename() != ".lock") fs::remove_all(entry.path());
}

// launch.yaml: the run file and design file launched, when, and by which FlapIR.
void write_launch_file(const fs::path& dir, const std::string& run_file,
                       const std::string& design_file) {
  const std::time_t now = std::time(nullptr);
  char when[32];
  std::strftime(when, sizeof when, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
  YAML::Emitter e;
  e << YAML::Comment("How this run was launched (flapir optimize).") << YAML::BeginMap
    << YAML::Key << "run_file" << YAML::Value << fs::absolute(run_file).lexically_normal().string()
    << YAML::Key << "design_file" << YAML::Value << design_file << YAML::Key << "launched"
    << YAML::Value << when << YAML::Key << "flapir_version" << YAML::Value
    << io::version_text() << YAML::EndMap;
  io::write_file_atomically((dir / "launch.yaml").string(), std::string(e.c_str()) + "\n");
}

// The YAML mapping in `path`, or an empty node when it is missing or unreadable (status and
// launch files are informative: a run is read from its checkpoint).
YAML::Node read_info_file(const fs::path& path) {
  try {
    if (!fs::is_regular_file(path)) return YAML::Node();
    const YAML::Node n = YAML::LoadFile(path.string());
    return n.IsMap() ? n : YAML::Node();
  } catch (const YAML::Exception&) {
    return YAML::Node();
  }
}

std::string info_text(const YAML::Node& map, const char* key) {
  if (!map || !map[key] || !map[key].IsScalar()) return "";
  return map[key].as<std::string>();
}

// Number of data rows in a CSV log (lines after the header; 0 when missing).
long data_rows(const fs::path& path) {
  std::ifstream in(path);
  long n = -1;
  for (std::string line; std::getline(in, line);) ++n;
  return std::max(n, 0L);
}

// Refuses (InputError naming the checkpoint and its key) a checkpoint whose content does not
// fit this run: sizes, bounds, counts. (parse_checkpoint checks what needs no config.)
void check_fits(const Checkpoint& c, const RunFiles& run, const std::string& file) {
  const io::RunConfig& cfg = run.config();
  const std::size_t n = cfg.variables.size(), m = cfg.objectives.size(),
                    k = cfg.constraints.size();
  const auto& lo = run.problem().lower_bounds();
  const auto& hi = run.problem().upper_bounds();
  const auto fail = [&](const std::string& key, const std::string& what) {
    throw InputError(file, 0, key, what + ": the checkpoint does not belong to this run or was edited");
  };
  const auto check_member = [&](const opt::Individual& ind, const std::string& key) {
    if (ind.x.size() != n) fail(key, "a design with " + std::to_string(ind.x.size()) + " variables, not " + std::to_string(n));
    for (std::size_t i = 0; i < n; ++i)
      if (!(ind.x[i] >= lo[i] && ind.x[i] <= hi[i]))
        fail(key, cfg.variables[i].path + " = " + number_text(ind.x[i]) + " outside its bounds");
    if (ind.evaluation.ok && (ind.evaluation.objectives.size() != m || ind.evaluation.constraints.size() != k))
      fail(key, "an evaluation with the wrong number of objectives or constraints");
  };
  const std::size_t population = c.state.population.size();
  const opt::DifferentialEvolution de(run.problem(), run.settings(c));
  if (population < 4) fail("population", "fewer than 4 members");
  if (const std::string wrong = de.check_state(c.state); !wrong.empty()) {
    const std::size_t colon = wrong.find(':');
    fail(wrong.substr(0, colon), wrong.substr(colon + 2));
  }
  for (const opt::Individual& ind : c.state.population) check_member(ind, "population");
  for (const opt::Individual& ind : c.state.archive) check_member(ind, "archive");
  if (m == 1 && !de.shrinks() && !c.state.archive.empty()) fail("archive", "an archive in a single-objective run");
  if (!de.shrinks() && c.max_generations > 0 && c.state.generation > c.max_generations)
    fail("generation", "generation " + std::to_string(c.state.generation) + " beyond the limit of " +
                           std::to_string(c.max_generations));
  // Each generation evaluates the population it starts with: classic DE a fixed one, jSO and
  // L-SHADE one that only shrinks (so between the current and the initial size per generation).
  const long long generations = c.state.generation + 1;
  const long long least = static_cast<long long>(population) * generations;
  const long long most = static_cast<long long>(de.population_size()) * generations;
  if (c.state.evaluations < least || c.state.evaluations > most)
    fail("evaluations", std::to_string(c.state.evaluations) + " evaluations after generation " +
                            std::to_string(c.state.generation) + " of " + std::to_string(population) +
                            " members");
  if (de.budget() > 0 && c.state.evaluations > de.budget()) fail("evaluations", "more evaluations than the budget");
  if (!c.hypervolume_reference.empty() && c.hypervolume_reference.size() != m)
    fail("hypervolume_reference", "a reference point of the wrong size");
  if (c.refinement) {
    check_member({c.refinement->start_x, c.refinement->start, 0.0, 0.0}, "refinement");
    check_member({c.refinement->x, c.refinement->best, 0.0, 0.0}, "refinement");
  }
}

// One process's work on a run directory, holding its lock from open to finish.
class Session {
 public:
  Session(const fs::path& dir, const RunOptions& options, DirectoryLock lock)
      : dir_(dir), options_(options), lock_(std::move(lock)), files_(dir),
        started_(std::chrono::steady_clock::now()) {}

  // Opens the run (`fresh`: a new one) and runs it to its end or to a stop request.
  RunOutcome run(bool fresh, int extra_generations, bool use_previous) {
    if (fresh || first_generation_never_completed(use_previous)) {
      open_new();
    } else if (!open_checkpoint(extra_generations, use_previous)) {
      return RunOutcome::kAlreadyFinished;
    }
    try {
      if (!evolve() || !refine_best()) return RunOutcome::kInterrupted;
      finish();
      return RunOutcome::kFinished;
    } catch (const std::exception& e) {
      record_failure(e.what());
      throw;
    }
  }

 private:
  fs::path checkpoint_link() const { return dir_ / "checkpoint"; }
  fs::path previous_link() const { return dir_ / "checkpoint.prev"; }

  void say(const std::string& m) const {
    if (options_.on_message) options_.on_message(m);
  }
  bool stop_requested() const {
    return options_.stop_requested && options_.stop_requested->load() != 0;
  }
  double elapsed() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count();
  }

  // The checkpoint at `file`, read (read_checkpoint) and checked against this run's content
  // (check_fits): InputError when it is damaged or cannot belong to the run.
  Checkpoint read_fitting(const fs::path& file) const {
    Checkpoint c = read_checkpoint(file.string());
    check_fits(c, files_, file.string());
    return c;
  }

  // "the previous checkpoint (generation N) is intact: resume from it with
  // --use-previous-checkpoint" when checkpoint.prev can continue this run; "" when it cannot.
  std::string previous_checkpoint_way_on() const {
    if (!fs::exists(fs::symlink_status(previous_link()))) return "";
    try {
      const Checkpoint previous = read_fitting(previous_link());
      if (previous.config_hash != files_.config_hash()) return "";
      return "the previous checkpoint (generation " + std::to_string(previous.state.generation) +
             ") is intact: resume from it with --use-previous-checkpoint";
    } catch (const InputError&) {
      return "";
    }
  }

  // True when the run has no checkpoint and nothing says it ever had one: its first
  // generation never completed, so it starts again. A run whose logs hold generations or
  // that has a previous checkpoint is refused instead of being restarted.
  bool first_generation_never_completed(bool use_previous) const {
    if (use_previous || fs::exists(fs::symlink_status(checkpoint_link()))) return false;
    if (fs::exists(fs::symlink_status(previous_link()))) {
      const std::string way_on = previous_checkpoint_way_on();
      throw InputError(checkpoint_link().string(), 0, "",
                       "the checkpoint is missing; " +
                           (way_on.empty() ? "the previous checkpoint is damaged too; start again "
                                             "with flapir optimize --overwrite"
                                           : way_on));
    }
    const long rows = data_rows(dir_ / "fitness.csv");
    if (rows > 0)
      throw InputError(checkpoint_link().string(), 0, "",
                       "the checkpoint is missing though fitness.csv logs " + std::to_string(rows) +
                           " generations: refusing to restart the run over its logs; start a new "
                           "run with flapir optimize (--overwrite replaces this one)");
    return true;
  }

  // A new run: logs with their headers, limits from the run file.
  void open_new() {
    ck_.config_hash = files_.config_hash();
    ck_.algorithm = io::algorithm_name(files_.config().optimizer.algorithm);
    ck_.max_generations = files_.config().optimizer.max_generations;
    ck_.max_evaluations = files_.config().optimizer.max_evaluations;
    io::write_file_atomically((dir_ / "fitness.csv").string(), files_.fitness_header());
    io::write_file_atomically((dir_ / "evaluations.csv").string(), files_.evaluations_header());
    open_logs_and_optimizer();
    opt::GenerationRecord record;
    ck_.state = de_->initialise(*evaluator_, &record);
    commit_generation(record);
  }

  // Reads the checkpoint (or the previous one), checks it against the run and its logs,
  // truncates the logs to it and applies `extra_generations`. False: the run is finished and
  // there is nothing to do.
  bool open_checkpoint(int extra_generations, bool use_previous) {
    const fs::path path = use_previous ? previous_link() : checkpoint_link();
    if (use_previous && !fs::exists(fs::symlink_status(path)))
      throw InputError(path.string(), 0, "", "no previous checkpoint to resume from");
    try {
      ck_ = read_fitting(path);
    } catch (const InputError& e) {
      const std::string way_on = use_previous ? "" : previous_checkpoint_way_on();
      if (way_on.empty()) throw;
      throw InputError(e.file(), e.line(), e.key(), e.message() + "; " + way_on);
    }
    if (ck_.config_hash != files_.config_hash()) {
      // A previous checkpoint of this config says the checkpoint is another run's; none says
      // the run files changed.
      const std::string way_on = use_previous ? "" : previous_checkpoint_way_on();
      if (way_on.empty())
        throw InputError((dir_ / "run.yaml").string(), 0, "",
                         "run.yaml or base_design.yaml changed since the checkpoint was written; "
                         "start a new run with flapir optimize instead");
      throw InputError(path.string(), 0, "config",
                       "written for another run.yaml or base_design.yaml than this directory's; " + way_on);
    }
    // The optimiser the run started with, recorded from here on (see RunFiles::settings).
    ck_.algorithm = io::algorithm_name(files_.settings(ck_).algorithm);
    // The logs and the sizes the checkpoint records for them.
    const std::pair<const char*, std::uint64_t> logs[] = {{"fitness.csv", ck_.fitness_log_bytes},
                                                          {"evaluations.csv", ck_.evaluations_log_bytes}};
    for (const auto& [name, size] : logs) {
      const fs::path log = dir_ / name;
      if (!fs::is_regular_file(log) || fs::file_size(log) < size)
        throw InputError(log.string(), 0, "",
                         "the log is shorter than the checkpoint records (" +
                             std::to_string(size) + " bytes): it was truncated or replaced");
    }
    const bool refined = ck_.refinement.has_value() || !files_.config().refine;
    if (extra_generations == 0 && !ck_.state.stop_reason.empty() && refined) {
      say("the run finished (" + ck_.state.stop_reason + " after generation " +
          std::to_string(ck_.state.generation) +
          "); nothing to do: flapir resume RUN_DIR --generations N extends it");
      return false;
    }
    if (use_previous) set_aside_damaged_checkpoint();
    for (const auto& [name, size] : logs) fs::resize_file(dir_ / name, size);  // rows after the checkpoint
    ++ck_.sessions;
    if (extra_generations > 0) {
      // A budget (jSO and L-SHADE always run on one) grows by N generations of the current
      // population.
      ck_.max_evaluations = opt::DifferentialEvolution(files_.problem(), files_.settings(ck_)).budget();
      ck_.max_generations = std::max(ck_.max_generations, ck_.state.generation) + extra_generations;
      if (ck_.max_evaluations > 0)
        ck_.max_evaluations += static_cast<long long>(extra_generations) *
                               static_cast<long long>(ck_.state.population.size());
      ck_.state.stop_reason.clear();
      ck_.refinement.reset();
    }
    open_logs_and_optimizer();
    if (ck_.state.stop_reason.empty()) ck_.state.stop_reason = de_->stop_reason(ck_.state);
    say("resuming at generation " + std::to_string(ck_.state.generation) + " (" +
        std::to_string(ck_.state.evaluations) + " evaluations)");
    return true;
  }

  // Resuming from checkpoint.prev: whatever `checkpoint` is (a link to a damaged file, another
  // run's checkpoint, a directory) is renamed to checkpoint.damaged[.N], never deleted, and
  // `checkpoint` becomes a link to the previous checkpoint's file.
  void set_aside_damaged_checkpoint() {
    const fs::path link = checkpoint_link();
    if (fs::exists(fs::symlink_status(link))) {
      fs::path aside = dir_ / "checkpoint.damaged";
      for (int i = 1; fs::exists(fs::symlink_status(aside)); ++i)
        aside = dir_ / ("checkpoint.damaged." + std::to_string(i));
      fs::rename(link, aside);
      say("kept the damaged checkpoint as " + aside.filename().string());
    }
    std::error_code ec;
    const fs::path target = fs::read_symlink(previous_link(), ec);
    if (ec)
      throw std::runtime_error(previous_link().string() + " is not a checkpoint link written by FlapIR");
    fs::create_symlink(target, link);
    io::sync_path(dir_.string());
  }

  void open_logs_and_optimizer() {
    const io::RunConfig& cfg = files_.config();
    de_ = std::make_unique<opt::DifferentialEvolution>(files_.problem(), files_.settings(ck_));
    const int threads = options_.rank0_threads >= 0
                            ? options_.rank0_threads
                            : evaluation_threads(options_.threads, cfg.threads);
    if (options_.cluster) {
      // The writer of each generation starts once the next batch is dispatched (see
      // commit_generation()).
      evaluator_ =
          options_.cluster->evaluator(files_.problem(), threads, options_.threads, dir_.string(),
                                      files_.config_hash(), [this] { writer_.release(); });
      writer_start_ = options_.cluster->size() > 1 ? BackgroundTask::Start::kOnRelease
                                                   : BackgroundTask::Start::kNow;
      if (!options_.cluster->layout().empty()) say("evaluating on " + options_.cluster->layout());
    } else {
      evaluator_ = std::make_unique<opt::BatchEvaluator>(files_.problem(), threads);
    }
    fitness_ = std::make_unique<AppendLog>(dir_ / "fitness.csv");
    evaluations_ = std::make_unique<AppendLog>(dir_ / "evaluations.csv");
    written_ = ck_;  // the logs' sizes as opened
    wall_before_ = ck_.wall_time_s;
  }

  // Generations until a stopping rule holds. False: stopped by a request (checkpointed).
  bool evolve() {
    while (ck_.state.stop_reason.empty()) {
      if (stop_requested()) {
        settle_files();
        stop_here(nullptr);
        say("stopped at generation " + std::to_string(ck_.state.generation) +
            "; continue with: flapir resume " + dir_.string());
        return false;
      }
      opt::GenerationRecord record;
      de_->step(ck_.state, *evaluator_, &record);
      commit_generation(std::move(record));
    }
    settle_files();
    return true;
  }

  // What the writer needs of a generation besides the checkpoint.
  struct GenerationFiles {
    opt::GenerationRecord record;
    GenerationStats stats;
    std::size_t best = 0;
  };

  // Reports a generation's progress (here, so that a stop it asks for comes before the next
  // generation) and hands its logs, checkpoint and (at durable points) results to the writer,
  // which starts on them at once or, on rank 0 of a cluster run, once the next batch is
  // dispatched; there the writer reports the progress too (on this machine a line written to
  // mpirun's pipe held rank 0 for 0.5 ms, most of its work between batches of 1024 designs).
  void commit_generation(opt::GenerationRecord record) {
    const double now = elapsed();
    ck_.wall_time_s = wall_before_ + now;
    files_.fix_reference(ck_);
    const bool durable = now - last_durable_ >= kDurableInterval || !ck_.state.stop_reason.empty();
    if (durable) last_durable_ = now;
    session_evaluations_ += static_cast<long long>(record.x.size());
    // std::function needs a copyable callable: this is shared, not copied again.
    auto generation = std::make_shared<GenerationFiles>();
    generation->best = de_->best_index(ck_.state);
    generation->stats = files_.statistics(ck_, generation->best);
    generation->record = std::move(record);
    const double rate = static_cast<double>(session_evaluations_) / std::max(now, 1e-9);
    const bool report_on_writer = writer_start_ == BackgroundTask::Start::kOnRelease;
    if (!report_on_writer) report_progress(ck_, generation->stats, rate);
    settle_files();
    written_ = ck_;  // assigned over the last copy, reusing its vectors' memory
    writer_.start(
        [this, generation, durable, report_on_writer, rate] {
          if (report_on_writer) report_progress(written_, generation->stats, rate);
          write_generation(written_, *generation, durable);
        },
        writer_start_);
  }

  // On the writer: the files of generation `c` (its log sizes set here, which settle_files()
  // reads).
  void write_generation(Checkpoint& c, const GenerationFiles& g, bool durable) {
    evaluations_->write(files_.evaluation_rows(c.state.generation, "de", g.record));
    fitness_->write(files_.fitness_row(c, g.stats));
    c.evaluations_log_bytes = evaluations_->sync(durable);
    c.fitness_log_bytes = fitness_->sync(durable);
    write_checkpoint(c, checkpoint_link().string(), durable ? io::Durability::kSynced : io::Durability::kUnsynced);
    if (durable) files_.write_results(c, g.best, "running");
  }

  // Waits for the writer (rethrowing its failure); the checkpoint in memory then records the
  // logs' sizes as written.
  void settle_files() {
    writer_.wait();
    ck_.evaluations_log_bytes = written_.evaluations_log_bytes;
    ck_.fitness_log_bytes = written_.fitness_log_bytes;
  }

  // The progress after the generation of checkpoint `c` (ck_, or its copy on the writer), at
  // `rate` evaluations per second.
  void report_progress(const Checkpoint& c, const GenerationStats& stats, double rate) const {
    if (!options_.on_generation) return;
    RunProgress p;
    p.generation = c.state.generation;
    // jSO and L-SHADE have no generation limit: their budget is in evaluations.
    p.max_generations = de_->shrinks() ? 0 : c.max_generations;
    p.evaluations = c.state.evaluations;
    p.max_evaluations = de_->budget();
    for (const auto& o : files_.config().objectives) p.objectives.push_back(o.output);
    p.best = stats.best;
    p.feasible_fraction = stats.feasible;
    p.hypervolume = stats.hypervolume;
    p.evaluations_per_second = rate;
    rate = std::max(rate, 1e-9);
    const double per_generation = static_cast<double>(c.state.population.size()) / rate;
    // The nearer of the limits set (NaN when none is: a tolerance stop cannot be foreseen).
    p.seconds_left = kNaN;
    if (p.max_generations > 0)
      p.seconds_left = (p.max_generations - c.state.generation) * per_generation;
    if (p.max_evaluations > 0)
      p.seconds_left = std::fmin(
          p.seconds_left, static_cast<double>(p.max_evaluations - c.state.evaluations) / rate);
    options_.on_generation(p);
  }

  // NLopt on the DE's best design, once, when the run file asks for it; with several
  // objectives on the compromise point (the design best.yaml holds), the first objective
  // improved with the others held at their values (epsilon constraint). False: stopped by a
  // request before NLopt ended; its evaluations are in evaluations.csv and its best so far in
  // best.yaml, but the checkpoint does not hold it, so a resume restarts it.
  bool refine_best() {
    const io::RunConfig& cfg = files_.config();
    if (!cfg.refine || ck_.refinement) return true;
    const bool multi = cfg.objectives.size() > 1;
    std::size_t chosen = 0;
    const opt::Individual b = files_.results(ck_, de_->best_index(ck_.state), &chosen)[chosen];
    opt::EpsilonConstraint held;
    held.bounds = b.evaluation.objectives;
    std::string others;
    for (std::size_t k = 1; k < cfg.objectives.size(); ++k) others += (k > 1 ? ", " : "") + cfg.objectives[k].output;
    say((multi ? "refining the compromise point with NLopt (" + cfg.objectives[0].output + ", with " + others +
                     (cfg.objectives.size() > 2 ? " held at their values; " : " held at its value; ")
               : std::string("refining the best design with NLopt (")) +
        std::to_string(cfg.refinement.max_evaluations) + " evaluations at most)");
    opt::RefinementResult r = opt::refine(files_.problem(), b.x, b.evaluation, cfg.refinement,
                                          options_.stop_requested, multi ? &held : nullptr);
    ck_.wall_time_s = wall_before_ + elapsed();
    evaluations_->write(files_.evaluation_rows(ck_.state.generation, "refine", r.trace));
    const auto objective = [&](const opt::Evaluation& e) {
      return e.ok ? number_text(files_.problem().objective_value(0, e)) : std::string("failed");
    };
    if (r.interrupted) {
      stop_here(&r);
      say("stopped during the refinement after " + std::to_string(r.evaluations) +
          " evaluations (best so far " + objective(r.best) +
          ", in best.yaml); flapir resume " + dir_.string() +
          " restarts the refinement from the same design, which gives the uninterrupted result");
      return false;
    }
    say("refinement (" + r.algorithm + ", " + std::to_string(r.rounds) +
        (r.rounds == 1 ? " round, " : " rounds, ") + std::to_string(r.evaluations) +
        " evaluations, last round " + r.nlopt_result + "): " + cfg.objectives[0].output + " " + objective(r.start) + " -> " +
        objective(r.best) +
        (r.improved ? (multi ? " (the refined design joins the front and is best.yaml)" : "")
                    : (multi ? " (no gain: the compromise point stands)" : " (no gain: the DE's best stands)")));
    ck_.refinement = std::move(r);
    ck_.evaluations_log_bytes = evaluations_->sync(true);
    write_checkpoint(ck_, checkpoint_link().string());
    return true;
  }

  // A stop request: everything reaches the disk and status.yaml says "interrupted".
  void stop_here(const opt::RefinementResult* refinement) {
    evaluations_->sync(true);
    fitness_->sync(true);
    io::sync_path(checkpoint_link().string());
    io::sync_path(dir_.string());  // the checkpoint links
    files_.write_results(ck_, de_->best_index(ck_.state), "interrupted", "", refinement);
  }

  void finish() {
    files_.write_results(ck_, de_->best_index(ck_.state), "finished");
    say("finished: " + ck_.state.stop_reason + " after generation " +
        std::to_string(ck_.state.generation) + ", " + std::to_string(ck_.state.evaluations) +
        " evaluations");
  }

  // status.yaml says "failed" and why, when it can still be written (a full disk may refuse
  // even that; a run nobody holds then reads as stopped).
  void record_failure(const std::string& why) noexcept {
    if (!de_ || ck_.state.population.empty()) return;
    try {
      settle_files();
    } catch (...) {  // the writer's own failure: `why` is the run's
    }
    try {
      files_.write_results(ck_, de_->best_index(ck_.state), "failed", why);
    } catch (const std::exception&) {
    }
  }

  fs::path dir_;
  const RunOptions& options_;
  DirectoryLock lock_;
  RunFiles files_;
  Checkpoint ck_;
  std::unique_ptr<opt::DifferentialEvolution> de_;
  std::unique_ptr<opt::Evaluator> evaluator_;
  std::unique_ptr<AppendLog> fitness_, evaluations_;
  Checkpoint written_;  // the writer's copy of the generation it writes (and the logs' sizes after it)
  // After what it writes with: it ends first.
  BackgroundTask writer_{BackgroundTask::Scheduling::kBatch};
  // kOnRelease on rank 0 of a cluster run: the writer waits until the next batch's first
  // chunks are sent (or until the files are settled), not to delay them.
  BackgroundTask::Start writer_start_ = BackgroundTask::Start::kNow;
  std::chrono::steady_clock::time_point started_;
  double wall_before_ = 0.0, last_durable_ = -1e300;
  long long session_evaluations_ = 0;
};

void require_run_directory(const fs::path& dir) {
  if (!fs::is_directory(dir) || !fs::is_regular_file(dir / "run.yaml"))
    throw InputError(dir.string(), 0, "", "not a FlapIR run directory (no run.yaml)");
}

}  // namespace

RunOutcome launch_optimization(const std::string& run_file, const std::string& run_dir,
                               bool overwrite, const RunOptions& options) {
  const io::RunConfig config = io::load_run_config(run_file);
  const fs::path dir(run_dir);
  const bool existed = fs::exists(fs::symlink_status(dir));
  if (existed && !fs::is_directory(dir))
    throw InputError(run_dir, 0, "", "exists and is not a directory");
  bool empty = true;
  if (existed)
    for (const auto& entry : fs::directory_iterator(dir)) empty = empty && entry.path().filename() == ".lock";
  if (!empty && !overwrite)
    throw InputError(run_dir, 0, "",
                     "the run directory exists; resume it with 'flapir resume " + run_dir +
                         "', choose another with -o, or pass --overwrite to replace it");
  if (!empty) require_replaceable(dir);  // before a lock file is left in a foreign directory
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw std::runtime_error("cannot create " + run_dir + ": " + ec.message());
  DirectoryLock lock(dir);  // before anything is deleted or written
  if (!empty) remove_run_files(dir);
  io::write_design(config.base, (dir / "base_design.yaml").string());
  io::write_run_config(config, "base_design.yaml", (dir / "run.yaml").string());
  write_launch_file(dir, run_file, config.design_file);
  if (options.on_message) options.on_message("run directory " + run_dir);
  return Session(dir, options, std::move(lock)).run(true, 0, false);
}

RunOutcome resume_optimization(const std::string& run_dir, const RunOptions& options,
                               int extra_generations, bool use_previous_checkpoint) {
  const fs::path dir(run_dir);
  require_run_directory(dir);
  DirectoryLock lock(dir);
  return Session(dir, options, std::move(lock)).run(false, extra_generations, use_previous_checkpoint);
}

RunSnapshot read_run(const std::string& run_dir) {
  const fs::path dir(run_dir);
  require_run_directory(dir);
  if (!fs::exists(fs::symlink_status(dir / "checkpoint")))
    throw InputError(run_dir, 0, "", "the run has no checkpoint yet (its first generation is still running)");
  const RunFiles run(dir);
  RunSnapshot s;
  s.config = run.config();
  s.problem = std::make_shared<const study::FlappingProblem>(run.problem());
  s.checkpoint = read_checkpoint((dir / "checkpoint").string());
  check_fits(s.checkpoint, run, (dir / "checkpoint").string());
  s.settings = run.settings(s.checkpoint);
  const opt::DifferentialEvolution de(*s.problem, s.settings);
  s.designs = run.results(s.checkpoint, de.best_index(s.checkpoint.state), &s.chosen);
  // State: status.yaml's, except that a "running" run nobody holds was killed.
  const YAML::Node status = read_info_file(dir / "status.yaml");
  s.state = info_text(status, "state");
  s.failure = info_text(status, "failure");
  if (s.state.empty() || s.state == "running") s.state = DirectoryLock::held(dir) ? "running" : "stopped";
  const YAML::Node launch = read_info_file(dir / "launch.yaml");
  s.run_file = info_text(launch, "run_file");
  s.design_file = info_text(launch, "design_file");
  if (s.design_file.empty()) s.design_file = s.config.design_file;
  s.launched = info_text(launch, "launched");
  return s;
}

}  // namespace flapir::run
