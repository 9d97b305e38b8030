// An optimisation run on disk: the run directory, its logs, its checkpoint, and the loop that
// launches, continues and finishes a run (`flapir optimize` and `flapir resume`).
//
// A run directory holds:
//   run.yaml, base_design.yaml   the run file and its base design, as read at launch
//   launch.yaml                  where they came from and when the run was launched
//   checkpoint, checkpoint.prev  the state after the last and the previous generation
//   fitness.csv                  one row per generation
//   evaluations.csv              every design evaluated
//   pareto.csv                   the non-dominated designs (one objective: the best design)
//   best.yaml                    the best (or compromise Pareto) design, runnable by simulate
//   status.yaml                  state, limits, best values, refinement gain
//   .lock                        flock()ed by the one process running the run
//   report/, best/               flapir report's output; the main job's simulation of best.yaml
#pragma once

#include <atomic>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "flapir/run/checkpoint.hpp"
#include "flapir/run/cluster.hpp"
#include "flapir/io/run_config.hpp"
#include "flapir/study/flapping_problem.hpp"

namespace flapir::run {

// What the run reports after each generation.
struct RunProgress {
  int generation = 0;             // generations completed
  int max_generations = 0;        // 0: no generation limit
  long long evaluations = 0;
  long long max_evaluations = 0;  // 0: no budget
  std::vector<std::string> objectives;  // the objectives' output names
  std::vector<double> best;       // best feasible value of each, user units (NaN: none feasible)
  double feasible_fraction = 0.0; // of the population
  double hypervolume = 0.0;       // several objectives; NaN otherwise
  double evaluations_per_second = 0.0;
  double seconds_left = 0.0;      // estimate; NaN when unknown
};

struct RunOptions {
  int threads = 0;  // > 0 overrides the run file's evaluation.threads (see evaluation_threads())
  // The MPI job whose ranks evaluate the batches (rank 0 runs the run); null: this process's
  // threads alone.
  Cluster* cluster = nullptr;
  // >= 0: rank 0's own evaluation threads (this process's, in a cluster of one), 0 making it
  // a dispatcher only (a cluster of several ranks only); -1: as every rank's (`threads`).
  int rank0_threads = -1;
  // Checked after every generation: non-zero stops the run there, checkpointed.
  const std::atomic<int>* stop_requested = nullptr;
  // Called after every generation (may be empty); on rank 0 of a cluster of several ranks, on
  // the run's writer thread once the next batch is dispatched, so that a stop it asks for
  // takes effect a generation later there.
  std::function<void(const RunProgress&)> on_generation;
  std::function<void(const std::string&)> on_message;     // notes for the user; may be empty
};

// kAlreadyFinished: resumed a finished run without more generations; nothing was written.
enum class RunOutcome { kFinished, kInterrupted, kAlreadyFinished };

// Launches a new run: reads and checks `run_file` (InputError on bad input, before anything
// is written), creates `run_dir` holding run.yaml, base_design.yaml and launch.yaml, and runs
// it as resume_optimization() does, holding the directory's lock from before the first file
// is written to the end. An existing non-empty `run_dir` is refused (InputError) unless
// `overwrite`; even then it is refused when it is not a FlapIR run directory (no run.yaml, or
// files FlapIR does not write) or another process holds it, and nothing is deleted.
RunOutcome launch_optimization(const std::string& run_file, const std::string& run_dir,
                               bool overwrite, const RunOptions& options);

// Continues the run in `run_dir` from its checkpoint (from the start when its first
// generation never completed) until a stopping rule holds, then refines the best design with
// NLopt when the run file asks for it and writes the final outputs. `extra_generations` > 0
// extends the limits of a run by that many generations (and its evaluation budget, if any,
// by as many populations). `use_previous_checkpoint` resumes from checkpoint.prev (the
// damaged `checkpoint` is kept as checkpoint.damaged). A stop request lets the generation in
// flight finish, or stops the refinement before its next evaluation (a resumed run restarts
// the refinement from the same start, so its result equals an uninterrupted run's).
// Throws InputError for a damaged or missing checkpoint of a run that has logged generations,
// damaged logs, or a run file changed since the checkpoint; std::runtime_error when another
// process holds the run directory or files cannot be written (status.yaml then says
// "failed" and why, when it can still be written).
RunOutcome resume_optimization(const std::string& run_dir, const RunOptions& options,
                               int extra_generations = 0, bool use_previous_checkpoint = false);

// A run as it stands on disk (running, stopped, killed or finished), for reports.
struct RunSnapshot {
  io::RunConfig config;                                // run.yaml
  std::shared_ptr<const study::FlappingProblem> problem;
  Checkpoint checkpoint;                           // the latest
  opt::DeSettings settings;                        // the optimiser's, with the checkpoint's limits
  std::vector<opt::Individual> designs;            // the rows of pareto.csv, in order
  std::size_t chosen = 0;                          // the one in best.yaml
  std::string state;      // finished | interrupted | running | failed | stopped (killed or crashed)
  std::string failure;    // why, when failed
  std::string run_file;   // the run file launched (launch.yaml; empty when unknown)
  std::string design_file;  // the base design it named (launch.yaml; else run.yaml's copy)
  std::string launched;   // UTC time of the launch, ISO 8601
};

// Reads `run_dir` without changing it. Throws InputError when it is not a run directory or
// has no readable checkpoint yet.
RunSnapshot read_run(const std::string& run_dir);

}  // namespace flapir::run
