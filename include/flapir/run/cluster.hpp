// The processes of one `flapir optimize` or `flapir resume` started by an MPI launcher
// (mpirun, srun): rank 0 runs the optimiser and writes every file of the run directory; every
// rank, rank 0 included unless it was given no threads (--rank0-threads 0: it only
// dispatches), evaluates designs on its own threads. Without a launcher, or in a
// build without MPI, the cluster is this process alone and nothing here communicates.
//
// Protocol (rank 0 to the workers, ranks >= 1):
//   start  the run directory, the hash of its run.yaml and base_design.yaml, the --threads
//          option. Each worker reads the run itself (the directory must be on a filesystem
//          every node sees), checks that the hash matches, and answers ready (its thread count
//          and host) or failed (why).
//   work   a chunk of a batch: its first index and its design vectors. The worker evaluates
//          it with its BatchEvaluator and sends back the results, bit for bit (results are
//          placed by index, so they do not depend on which rank evaluated which design), with
//          how long it waited for the chunk. Rank 0 answers each result with the worker's
//          next chunk (see below: a worker may have two in flight).
//   lead   (node groups only) to the lowest worker rank of each host with two or more: the
//          other workers of its host and their threads. It becomes their leader: it takes
//          the chunks for the group's threads together from rank 0 and spreads each over
//          them and its own threads but one (its main thread, dispatching, keeps a core; a
//          one-thread leader only dispatches) as rank 0 spreads a batch (work messages from
//          the leader, results back to it), then answers rank 0 with the whole chunk's
//          results. Rank 0 then handles two messages per group chunk instead of two per
//          worker chunk.
//   end    the exit code every rank exits with.
// A worker that receives SIGINT, SIGTERM, SIGUSR1 or SIGUSR2 forwards it to rank 0 as a stop
// request (a group's member too, directly); rank 0 stops the run after the generation in
// flight, as for its own signals.
//
// Load balancing is dynamic (guided self-scheduling): each idle rank takes the next chunk of
// the batch, sized to its share of the threads of the remaining designs, halved, and rounded
// up to a multiple of the rank's threads (it evaluates a chunk at a time on all of them), so
// chunks shrink as the batch drains and a slow design delays one chunk only. A worker has a
// second chunk sent to it while the first is in hand, so that it is there when it finishes
// the first, as long as designs remain for every thread of the cluster.
//
// What MPI allows for a lost rank: Open MPI 4.1 has no fault tolerance (no ULFM), so when a
// rank dies, mpirun terminates every rank (SIGTERM, then SIGKILL after its
// odls_base_sigkill_timeout, 1 s). The run directory then holds the checkpoint of the last
// complete generation (written atomically), and `flapir resume RUN_DIR` continues from it on
// any number of ranks, with the results an uninterrupted run gives.
#pragma once

#include <atomic>
#include <functional>
#include <memory>
#include <string>

#include "flapir/opt/evaluator.hpp"

namespace flapir::run {

// What rank 0 sent and received, for the scaling figures (zero in a cluster of one).
struct ClusterStatistics {
  long long batches = 0;          // batches spread over the ranks
  long long designs = 0;          // designs in them
  long long designs_remote = 0;   // of which evaluated by the workers
  long long chunks = 0;           // work messages sent (one per chunk)
  long long bytes_sent = 0;       // by rank 0: start, lead, work and end messages
  long long bytes_received = 0;   // by rank 0: ready, result and stop messages
  double batch_seconds = 0.0;     // wall time inside batches
  double between_batches_seconds = 0.0;  // from the end of each batch to the start of the next
                                         // (rank 0's own work: the DE step, logs, checkpoint)
  double first_between_seconds = 0.0;    // of which after a session's first batch (its one-off
                                         // setup: the first copy of a generation for the
                                         // writer allocates; about 3 ms at 1024 designs)
  // Of the batches' time, what rank 0's main thread spent sending chunks and receiving and
  // unpacking results (not waiting), by the steady clock (the thread's CPU clock cost 1.6 us
  // a reading here, two per message, more than a message's work).
  double dispatch_seconds = 0.0;
  long long first_chunks = 0;              // each worker's first chunk of each batch
  double first_round_trip_seconds = 0.0;   // over them: from sending to receiving the results,
                                           // less the worker's wall time on the chunk (the
                                           // polls' delays at both ends; a node leader's
                                           // spreading of the chunk is in its time)
  double worker_wait_seconds = 0.0;  // over the other chunks: their workers' idle time before
                                     // them, from sending the previous results to receiving
                                     // the chunk (zero when it had already arrived)
};

class Cluster {
 public:
  // Joins the MPI job when this process was started by an MPI launcher (the environment of
  // Open MPI's mpirun, PMIx or PMI says so) and the build has MPI; otherwise a cluster of one.
  // `stop_signal` is the process's stop request (the signal number, 0 for none): workers
  // forward theirs, rank 0 stores the ones forwarded to it. Throws std::runtime_error when
  // launched as one of several MPI processes by a build without MPI (every process would run
  // the whole study).
  Cluster(int* argc, char*** argv, std::atomic<int>* stop_signal);
  // Leaves the MPI job (MPI_Finalize).
  ~Cluster();
  Cluster(const Cluster&) = delete;
  Cluster& operator=(const Cluster&) = delete;

  // Whether rank 0 groups the workers by node (the protocol's lead message): kAuto by
  // groups_by_node(), kByNode always (hosts with two or more workers), kNone never.
  enum class Grouping { kAuto, kByNode, kNone };
  // Rank 0, before evaluator(): how the next evaluator groups the workers (kAuto until set).
  void set_grouping(Grouping grouping) { grouping_ = grouping; }

  int rank() const { return rank_; }
  int size() const { return size_; }
  bool is_worker() const { return rank_ > 0; }

  // Rank 0: the evaluator of a run's batches. In a cluster of one, a BatchEvaluator with
  // `threads` (>= 1); otherwise the workers are started on `run_dir` (their replies awaited)
  // and batches are spread over every rank, `threads` being rank 0's own (0: the workers
  // evaluate everything, rank 0 only dispatches). `requested_threads` is
  // the --threads option (0: none), which each worker applies as rank 0 did. Throws
  // std::runtime_error naming the rank and host when a worker cannot read the run or sees
  // different run files (`config_hash` differs). With workers, `on_dispatched` (may be
  // empty) is called on rank 0's main thread in every batch once its first chunks are sent;
  // in a cluster of one, never.
  std::unique_ptr<opt::Evaluator> evaluator(const opt::Problem& problem, int threads,
                                            int requested_threads, const std::string& run_dir,
                                            const std::string& config_hash,
                                            std::function<void()> on_dispatched = {});

  // Workers: serves rank 0 (start, work) until it ends the job; returns the exit code it sent.
  int serve();

  // Rank 0: ends every worker's serve() with `exit_code` (once; later calls do nothing). Rank 0
  // must call it after every optimize or resume, however it ended, or the workers wait on.
  void release_workers(int exit_code);

  const ClusterStatistics& statistics() const { return statistics_; }
  // Rank 0, once the workers joined a run: "N MPI ranks on H hosts, T evaluation threads (per
  // rank: ...)"; empty before, and in a cluster of one.
  const std::string& layout() const { return layout_; }

 private:
  friend class ClusterEvaluator;
  int rank_ = 0, size_ = 1;
  bool joined_ = false;    // MPI_Init was called
  bool released_ = false;  // the end was sent
  Grouping grouping_ = Grouping::kAuto;
  std::atomic<int>* stop_signal_;
  ClusterStatistics statistics_;
  std::string layout_;
};

// With Cluster::Grouping::kAuto, workers are grouped by node beyond this many. By the
// README's model (10 ms designs, nodes of 32 one-thread ranks, rank 0 dispatching), rank 0
// talking to every worker is ahead or level up to 256 ranks (95-98 % against 94-95 %) and
// behind from 1024 (86 % against 94 % at one design per thread, 92 % against 94 % at four).
inline constexpr int kMostWorkersUngrouped = 512;

// Whether rank 0 groups `workers` worker ranks by node under `grouping`.
bool groups_by_node(Cluster::Grouping grouping, int workers);

// Threads this process evaluates on: `requested` (the --threads option) when > 0, else the
// run file's evaluation.threads when > 0, else the CPUs this process may run on (its affinity
// mask, which mpirun's binding and Slurm's --cpus-per-task set).
int evaluation_threads(int requested, int run_file_threads);

}  // namespace flapir::run
