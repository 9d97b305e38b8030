// flapir: the command line. Exit codes: 0 success, 1 run failure (non-finite result, cannot
// write output), 2 bad input (usage, design, run, polar or checkpoint file), 128 + signal
// number for an optimisation stopped by SIGINT, SIGTERM, SIGUSR1 or SIGUSR2 (checkpointed,
// resumable). Under an MPI launcher, rank 0 runs the command and every rank of an optimize or
// resume exits with its code (see flapir/run/cluster.hpp).
#include <CLI/CLI.hpp>
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <new>

#include "flapir/physics/flapping_mav.hpp"
#include "flapir/io/atomic_file.hpp"
#include "flapir/io/config_loader.hpp"
#include "flapir/io/input_error.hpp"
#include "flapir/run/cluster.hpp"
#include "flapir/run/optimization_run.hpp"
#include "flapir/run/report.hpp"
#include "flapir/io/results_writer.hpp"
#include "flapir/io/version.hpp"

namespace fs = std::filesystem;

namespace {

constexpr int kExitRunFailure = 1;
constexpr int kExitBadInput = 2;

int run_simulate(const std::string& config, std::string out_dir, double max_memory_mib,
                 double max_output_mib) {
  const flapir::io::LoadedDesign loaded = flapir::io::load_design(config);
  flapir::io::check_history_size(loaded.design, loaded.lines, config, max_memory_mib, max_output_mib);
  for (const std::string& note : loaded.notes) std::fprintf(stderr, "note: %s\n", note.c_str());
  if (out_dir.empty()) out_dir = (fs::path("results") / fs::path(config).stem()).string();
  std::error_code ec;
  fs::create_directories(out_dir, ec);
  if (ec) {
    std::fprintf(stderr, "flapir: cannot create output directory %s: %s\n", out_dir.c_str(),
                 ec.message().c_str());
    return kExitRunFailure;
  }
  flapir::FlappingMAV mav(loaded.design);
  flapir::History history;
  const flapir::Summary summary = mav.simulate(&history);
  const fs::path dir(out_dir);
  flapir::io::write_file_atomically((dir / "history.csv").string(),
                                    flapir::io::history_csv(history));
  flapir::io::write_file_atomically((dir / "summary.yaml").string(),
                                    flapir::io::summary_yaml(summary, mav.polar_use(), config));
  flapir::io::write_design(loaded.design, (dir / "design.yaml").string());
  std::printf("%s", flapir::io::summary_table(summary).c_str());
  std::printf("wrote %s/{history.csv, summary.yaml, design.yaml}\n", out_dir.c_str());
  if (!summary.finite) {
    std::fprintf(stderr, "flapir: the simulation produced non-finite loads\n");
    return kExitRunFailure;
  }
  if (summary.lifting_line_failures > 0)
    std::fprintf(stderr, "warning: the lifting line did not converge on %d steps\n",
                 summary.lifting_line_failures);
  std::fprintf(stderr, "%s", flapir::io::polar_use_warnings(mav.polar_use()).c_str());
  return 0;
}

std::atomic<int> g_stop_signal{0};
static_assert(std::atomic<int>::is_always_lock_free);

extern "C" void on_stop_signal(int signal_number) { g_stop_signal.store(signal_number); }

// SIGINT and SIGTERM, and SIGUSR1 and SIGUSR2, which Open MPI's mpirun forwards to every rank
// without killing them (it answers SIGINT and SIGTERM by terminating the job within a second).
void install_stop_handlers() {
  struct sigaction action {};
  action.sa_handler = on_stop_signal;
  sigemptyset(&action.sa_mask);
  for (int s : {SIGINT, SIGTERM, SIGUSR1, SIGUSR2}) sigaction(s, &action, nullptr);
}

std::string clock_text(double seconds) {
  if (!std::isfinite(seconds)) return "?";
  const long s = std::lround(seconds);
  char buf[32];
  std::snprintf(buf, sizeof buf, "%ld:%02ld", s / 60, s % 60);
  return buf;
}

// Whether stderr is a terminal (progress is then rewritten in place).
bool live_terminal() {
  static const bool live = isatty(STDERR_FILENO) != 0;
  return live;
}

// One progress line per generation on stderr (every objective's best); on a terminal the line
// is rewritten in place.
void print_progress(const flapir::run::RunProgress& p) {
  const bool live = live_terminal();
  char generations[32];
  if (p.max_generations > 0)
    std::snprintf(generations, sizeof generations, "%d/%d", p.generation, p.max_generations);
  else
    std::snprintf(generations, sizeof generations, "%d", p.generation);
  char evaluations[48];
  if (p.max_evaluations > 0)
    std::snprintf(evaluations, sizeof evaluations, "%lld/%lld", p.evaluations, p.max_evaluations);
  else
    std::snprintf(evaluations, sizeof evaluations, "%lld", p.evaluations);
  std::string best;
  for (std::size_t k = 0; k < p.objectives.size(); ++k) {
    char value[64];
    std::snprintf(value, sizeof value, " %.6g", p.best[k]);
    best += (k == 0 ? "  best " : ",  ") + p.objectives[k] + value;
  }
  char hv[48] = "";
  if (!std::isnan(p.hypervolume)) std::snprintf(hv, sizeof hv, "  hypervolume %.4g", p.hypervolume);
  std::fprintf(stderr, "%sgeneration %s  evaluations %s%s  feasible %3.0f%%%s  %.0f eval/s  %s left%s",
               live ? "\r\033[K" : "", generations, evaluations, best.c_str(),
               100.0 * p.feasible_fraction, hv, p.evaluations_per_second,
               clock_text(p.seconds_left).c_str(), live ? "" : "\n");
}

// Runs `launch` or `resume` with the stop handlers, progress and messages of the terminal,
// its batches spread over `cluster`.
template <typename Start>
int run_optimization(const std::string& run_dir, int threads, int rank0_threads,
                     flapir::run::Cluster& cluster, Start start) {
  if (rank0_threads == 0 && cluster.size() == 1) {
    std::fprintf(
        stderr,
        "flapir: --rank0-threads 0 (rank 0 dispatching only) needs MPI workers: start this "
        "command with mpirun -n 2 or more, or leave the option out\n");
    return kExitBadInput;
  }
  install_stop_handlers();
  flapir::run::RunOptions options;
  options.threads = threads;
  options.rank0_threads = rank0_threads;
  options.cluster = &cluster;
  options.stop_requested = &g_stop_signal;
  options.on_generation = print_progress;
  options.on_message = [](const std::string& m) {
    std::fprintf(stderr, "%s%s\n", live_terminal() ? "\n" : "", m.c_str());
  };
  const flapir::run::RunOutcome outcome = start(options);
  if (outcome == flapir::run::RunOutcome::kInterrupted) return 128 + g_stop_signal.load();
  if (outcome == flapir::run::RunOutcome::kAlreadyFinished) return 0;
  std::printf("wrote %s/{fitness.csv, evaluations.csv, pareto.csv, best.yaml, status.yaml}\n",
              run_dir.c_str());
  return 0;
}

// Runs `command`, turning its exceptions into the exit codes of the header (with a message).
template <typename Command>
int exit_code_of(Command command) {
  try {
    return command();
  } catch (const flapir::io::InputError& e) {
    std::fprintf(stderr, "flapir: %s\n", e.what());
    return kExitBadInput;
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "flapir: invalid design: %s\n", e.what());
    return kExitBadInput;
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "flapir: out of memory\n");
    return kExitRunFailure;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "flapir: %s\n", e.what());
    return kExitRunFailure;
  }
}

// What rank 0 of an MPI job sent and received, on stderr.
void print_cluster_statistics(const flapir::run::Cluster& cluster) {
  const flapir::run::ClusterStatistics& s = cluster.statistics();
  if (s.designs == 0) return;
  const double bytes = static_cast<double>(s.bytes_sent + s.bytes_received);
  std::fprintf(
      stderr,
      "cluster: %lld designs in %lld batches over %d ranks (%lld by the workers, in %lld chunks); "
      "rank 0 sent %lld and received %lld bytes (%.0f per design, %.0f per batch); %.4f s between "
      "batches (%.4f s of it after the first batch); batches %.3f s, of which dispatching %.4f s; "
      "%.1f us per first chunk's round trip beyond its evaluations, then %.1f us of waiting per "
      "chunk\n",
      s.designs, s.batches, cluster.size(), s.designs_remote, s.chunks, s.bytes_sent,
      s.bytes_received, bytes / static_cast<double>(s.designs),
      bytes / static_cast<double>(s.batches), s.between_batches_seconds, s.first_between_seconds,
      s.batch_seconds, s.dispatch_seconds,
      s.first_chunks > 0 ? 1e6 * s.first_round_trip_seconds / static_cast<double>(s.first_chunks)
                         : 0.0,
      s.chunks > s.first_chunks
          ? 1e6 * s.worker_wait_seconds / static_cast<double>(s.chunks - s.first_chunks)
          : 0.0);
}

}  // namespace

int main(int argc, char** argv) {
  // Under an MPI launcher every rank parses the same command line; rank 0 alone speaks.
  std::unique_ptr<flapir::run::Cluster> cluster;
  try {
    cluster = std::make_unique<flapir::run::Cluster>(&argc, &argv, &g_stop_signal);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "flapir: %s\n", e.what());
    return kExitBadInput;
  }
  const bool worker = cluster->is_worker();
  CLI::App app{"FlapIR: indicial-response blade-element aerodynamics of flapping wings"};
  app.set_version_flag("--version", "flapir " + flapir::io::version_text());
  app.require_subcommand(1);
  std::string config, out_dir;
  CLI::App* simulate = app.add_subcommand("simulate", "run one design from a YAML file");
  simulate->add_option("config", config, "design file (YAML)")->required();
  simulate->add_option("-o,--output", out_dir, "output directory (default results/<config name>)");
  double max_memory_mib = flapir::io::kDefaultMaxMemoryMiB, max_output_mib = flapir::io::kDefaultMaxOutputMiB;
  simulate->add_option("--max-memory", max_memory_mib, "refuse a history needing more memory, MiB")
      ->check(CLI::PositiveNumber)->capture_default_str();
  simulate->add_option("--max-output", max_output_mib, "refuse a history.csv larger than this, MiB")
      ->check(CLI::PositiveNumber)->capture_default_str();

  std::string run_file, run_dir;
  int threads = 0, rank0_threads = -1, extra_generations = 0;
  const char* rank0_help =
      "rank 0's own evaluation threads (default: as --threads); 0 (under mpirun): rank 0 "
      "only dispatches (best with one core per rank; with C cores per rank, C - 1 leaves it one)";
  std::string node_leaders = "auto";
  const char* node_leaders_help =
      "under mpirun: group the workers by node, each group's lowest rank spreading the group's "
      "chunks over it (auto: with more than 512 workers)";
  bool overwrite = false, use_previous = false;
  CLI::App* optimize = app.add_subcommand("optimize", "launch an optimisation run from a YAML run file");
  optimize->add_option("config", run_file, "run file (YAML)")->required();
  optimize->add_option("-o,--output", run_dir, "run directory (default results/<run file name>)");
  optimize->add_option("--threads", threads, "evaluation threads per process (default: the run file's, else the CPUs it may use)")
      ->check(CLI::Range(1, 1024));
  optimize->add_option("--rank0-threads", rank0_threads, rank0_help)->check(CLI::Range(0, 1024));
  optimize->add_option("--node-leaders", node_leaders, node_leaders_help)
      ->check(CLI::IsMember({"auto", "on", "off"}))
      ->capture_default_str();
  optimize->add_flag("--overwrite", overwrite, "replace an existing run directory");
  CLI::App* resume = app.add_subcommand("resume", "continue a stopped, killed or finished run");
  resume->add_option("run_dir", run_dir, "run directory")->required();
  resume->add_option("--generations", extra_generations, "run this many more generations")
      ->check(CLI::Range(1, 1000000));
  resume->add_option("--threads", threads, "evaluation threads per process (default: the run file's, else the CPUs it may use)")
      ->check(CLI::Range(1, 1024));
  resume->add_option("--rank0-threads", rank0_threads, rank0_help)->check(CLI::Range(0, 1024));
  resume->add_option("--node-leaders", node_leaders, node_leaders_help)
      ->check(CLI::IsMember({"auto", "on", "off"}))
      ->capture_default_str();
  resume->add_flag("--use-previous-checkpoint", use_previous,
                   "resume from checkpoint.prev (when the latest checkpoint is damaged)");
  int point = -1;
  CLI::App* report = app.add_subcommand("report", "write RUN_DIR/report/ (report.html, report.md, pictures)");
  report->add_option("run_dir", run_dir, "run directory")->required();
  report->add_option("--point", point, "row of pareto.csv to report (0-based; default: best.yaml's)")
      ->check(CLI::NonNegativeNumber);
  std::string report_dir;
  report->add_option("-o,--output", report_dir, "report directory (default RUN_DIR/report)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return worker ? 0 : app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return worker ? 0 : app.exit(e);
  } catch (const CLI::ParseError& e) {
    if (!worker) app.exit(e);
    return kExitBadInput;
  }
  if (worker) {  // the workers evaluate rank 0's run; the other commands run on rank 0 alone
    if (!*optimize && !*resume) return 0;
    install_stop_handlers();
    return cluster->serve();
  }
  cluster->set_grouping(node_leaders == "on"    ? flapir::run::Cluster::Grouping::kByNode
                        : node_leaders == "off" ? flapir::run::Cluster::Grouping::kNone
                                                : flapir::run::Cluster::Grouping::kAuto);
  const int code = exit_code_of([&]() -> int {
    if (*simulate) return run_simulate(config, out_dir, max_memory_mib, max_output_mib);
    if (*optimize) {
      if (run_dir.empty()) run_dir = (fs::path("results") / fs::path(run_file).stem()).string();
      return run_optimization(
          run_dir, threads, rank0_threads, *cluster, [&](const flapir::run::RunOptions& options) {
            return flapir::run::launch_optimization(run_file, run_dir, overwrite, options);
          });
    }
    if (*resume)
      return run_optimization(run_dir, threads, rank0_threads, *cluster,
                              [&](const flapir::run::RunOptions& options) {
                                return flapir::run::resume_optimization(
                                    run_dir, options, extra_generations, use_previous);
                              });
    if (*report) {
      flapir::run::ReportOptions options;
      options.point = point;
      options.output_dir = report_dir;
      const flapir::run::ReportResult r = flapir::run::write_report(run_dir, options);
      if (!r.missing.empty())
        std::fprintf(stderr, "warning: %zu pictures not drawn: %s\n", r.missing.size(), r.plot_error.c_str());
      std::printf("wrote %s/report.html and report.md (%zu pictures)\n", r.directory.c_str(), r.pictures.size());
    }
    return 0;
  });
  if (*optimize || *resume) {
    cluster->release_workers(code);
    if (cluster->size() > 1) print_cluster_statistics(*cluster);
  }
  return code;
}
