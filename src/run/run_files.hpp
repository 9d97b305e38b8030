// Private to flapir_run: what a run writes into its directory besides the checkpoint. The
// run's config and problem, the rows of fitness.csv and evaluations.csv, the generation
// statistics, and the result files (pareto.csv, best.yaml, status.yaml), plus the directory
// lock and the append-only logs.
#pragma once

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "flapir/io/run_config.hpp"
#include "flapir/opt/differential_evolution.hpp"
#include "flapir/run/checkpoint.hpp"
#include "flapir/study/flapping_problem.hpp"

namespace flapir::run::detail {

// An append-only log whose rows reach the disk (fsync) before the checkpoint names its size.
class AppendLog {
 public:
  // Opens `path` (which must exist) for appending. Throws std::runtime_error naming it.
  explicit AppendLog(const std::filesystem::path& path);
  ~AppendLog();
  AppendLog(const AppendLog&) = delete;
  AppendLog& operator=(const AppendLog&) = delete;

  // Appends `text` (buffered). Throws std::runtime_error naming the file and the reason.
  void write(const std::string& text);
  // Flushes (and fsyncs when `durable`); returns the file's size. Throws like write().
  std::uint64_t sync(bool durable);

 private:
  [[noreturn]] void fail() const;
  std::string path_;
  std::uint64_t size_;  // the file's size: at opening plus what was written since
  std::FILE* file_;
};

// An exclusive advisory lock (flock) on `dir`/.lock for the lifetime of the object: the one
// process that may write the run directory. Movable, so that a launch can hand it to the run.
class DirectoryLock {
 public:
  // Throws std::runtime_error when the lock file cannot be created or another process holds it.
  explicit DirectoryLock(const std::filesystem::path& dir);
  ~DirectoryLock();
  DirectoryLock(DirectoryLock&& other) noexcept;
  DirectoryLock& operator=(DirectoryLock&&) = delete;
  DirectoryLock(const DirectoryLock&) = delete;
  DirectoryLock& operator=(const DirectoryLock&) = delete;
  // Whether some process holds the lock on `dir` now (false when there is no lock file).
  static bool held(const std::filesystem::path& dir);

 private:
  int fd_;
};

// What fitness.csv and the progress line report of a generation, in user units.
struct GenerationStats {
  std::vector<double> best;       // per objective; NaN when nothing is feasible
  std::vector<double> mean, std;  // per objective, over the evaluated population
  double best_violation = 0.0, feasible = 0.0, failed = 0.0, f_mean = 0.0, cr_mean = 0.0;
  double hypervolume = 0.0;       // several objectives; NaN for one
};

// The run in memory: config, problem, and the text of the files it writes.
class RunFiles {
 public:
  // Reads `dir`/run.yaml (InputError when it or base_design.yaml is bad or unreadable).
  explicit RunFiles(const std::filesystem::path& dir);

  const io::RunConfig& config() const { return config_; }
  const study::FlappingProblem& problem() const { return problem_; }
  const std::filesystem::path& dir() const { return dir_; }
  // The run file's optimiser settings with the limits the checkpoint holds (resume can extend)
  // and the optimiser it records (a run keeps the one it started with).
  opt::DeSettings settings(const Checkpoint& c) const;
  // hash_text of run.yaml + base_design.yaml as they were read by the constructor.
  const std::string& config_hash() const { return config_hash_; }

  std::string evaluations_header() const;
  std::string fitness_header() const;
  // evaluations.csv rows of `record`: generation `generation`, stage "de" or "refine".
  std::string evaluation_rows(int generation, const char* stage,
                              const opt::GenerationRecord& record) const;
  std::string fitness_row(const Checkpoint& c, const GenerationStats& g) const;

  // Fixes the hypervolume reference once feasible designs exist: the run file's, or the
  // worst feasible value of each objective plus 10 % of its range.
  void fix_reference(Checkpoint& c) const;
  double hypervolume(const Checkpoint& c) const;
  // Best: the best member by the feasibility rules (one objective) or the best archived value
  // of each objective (several).
  GenerationStats statistics(const Checkpoint& c, std::size_t best) const;

  // The designs shown as the result: the single best (`refinement`'s best when it improved
  // on it; default: the checkpoint's), or the archive. Sets *chosen to the one in best.yaml.
  std::vector<opt::Individual> results(const Checkpoint& c, std::size_t best,
                                       std::size_t* chosen,
                                       const opt::RefinementResult* refinement = nullptr) const;
  // Rewrites pareto.csv, best.yaml and status.yaml atomically. `state`: running |
  // interrupted | finished | failed (`failure` says why); `refinement`: one in progress or
  // interrupted (default: the checkpoint's).
  void write_results(const Checkpoint& c, std::size_t best, const std::string& state,
                     const std::string& failure = "",
                     const opt::RefinementResult* refinement = nullptr) const;

 private:
  std::string design_columns_header() const;
  void append_results(std::string& row, const opt::Evaluation& e) const;
  void write_status(const Checkpoint& c, const opt::Individual& best, const std::string& state,
                    const std::string& failure, const opt::RefinementResult* refinement) const;

  std::filesystem::path dir_;
  io::RunConfig config_;
  study::FlappingProblem problem_;
  std::string config_hash_;
};

// The lines of a CSV text field: quoted when it holds a comma, a quote or a line break.
std::string csv_text(const std::string& s);

}  // namespace flapir::run::detail
