// The cluster of an MPI job (see cluster.hpp): joining it, the workers' serve loop and rank
// 0's evaluator that spreads each batch over the ranks (a ChunkDispatcher, which a node
// leader also has over its group). Only the main thread of a process calls MPI
// (MPI_THREAD_FUNNELED); a dispatcher's process evaluates its own chunks on a runner thread
// meanwhile (none on rank 0 with --rank0-threads 0). Waiting polls (MPI_Iprobe), since Open MPI's
// blocking receive spins a core for as long as it waits: rank 0 sleeps between polls (at most
// kMaxPollSleep) while its runner evaluates and spins once the runner is idle (always, when it
// has none); a worker spins for kWorkerSpin after each message it sent or received, then
// sleeps. Each worker has up to kChunksInFlight chunks sent to it at a time, so that its next
// chunk is there when it finishes one: the polls' delays then fall at a batch's start and end
// only.
//
// Built without MPI (FLAPIR_WITH_MPI 0), the cluster is always this process alone.
#include "flapir/run/cluster.hpp"

#include <sched.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <filesystem>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <stdexcept>
#include <thread>
#include <vector>

#include "background_task.hpp"
#include "flapir/opt/batch_evaluator.hpp"

#if FLAPIR_WITH_MPI
#include <mpi.h>

#include "run_files.hpp"
#endif

namespace flapir::run {

int evaluation_threads(int requested, int run_file_threads) {
  if (requested > 0) return requested;
  if (run_file_threads > 0) return run_file_threads;
  cpu_set_t cpus;
  CPU_ZERO(&cpus);
  if (sched_getaffinity(0, sizeof cpus, &cpus) == 0) return std::max(1, CPU_COUNT(&cpus));
  return static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

bool groups_by_node(Cluster::Grouping grouping, int workers) {
  return grouping == Cluster::Grouping::kByNode ||
         (grouping == Cluster::Grouping::kAuto && workers > kMostWorkersUngrouped);
}

namespace {

// The value of the first of `names` set in the environment as a number; -1 when none is.
int environment_number(std::initializer_list<const char*> names) {
  for (const char* name : names)
    if (const char* value = std::getenv(name)) return std::atoi(value);
  return -1;
}

// Whether an MPI launcher started this process: Open MPI's mpirun, a PMIx launcher (srun
// --mpi=pmix, prterun) or a PMI one (MPICH's hydra, srun --mpi=pmi2).
bool launched_by_mpi() {
  return environment_number({"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE"}) >= 0;
}

}  // namespace

#if FLAPIR_WITH_MPI

namespace {

constexpr auto kMaxPollSleep = std::chrono::microseconds(200);
constexpr int kChunksInFlight = 2;
// A worker spins this long after each message it sent or received: its threads are idle, and
// its next chunk or the next batch usually follows within rank 0's work between batches
// (about 0.5 ms). (Counted from the results it sent, not from the chunk it received: a chunk
// longer than this had left the worker sleeping at every batch's end.)
constexpr auto kWorkerSpin = std::chrono::microseconds(2000);

enum Tag : int { kStart = 1, kReady, kFailed, kWork, kResult, kStopRequest, kEnd, kLead };

// A message's bytes, written field by field (the ranks run the same binary on the same
// architecture: values travel as their bytes, doubles bit for bit).
class Packer {
 public:
  template <typename T>
  void put(const T& value) {
    static_assert(std::is_trivially_copyable_v<T>);
    const auto* p = reinterpret_cast<const char*>(&value);
    bytes_.insert(bytes_.end(), p, p + sizeof(T));
  }
  void put_doubles(const std::vector<double>& values) {
    put(static_cast<std::uint32_t>(values.size()));
    const auto* p = reinterpret_cast<const char*>(values.data());
    bytes_.insert(bytes_.end(), p, p + values.size() * sizeof(double));
  }
  void put_text(const std::string& text) {
    put(static_cast<std::uint32_t>(text.size()));
    bytes_.insert(bytes_.end(), text.begin(), text.end());
  }
  const std::vector<char>& bytes() const { return bytes_; }
  std::vector<char> take() { return std::move(bytes_); }

 private:
  std::vector<char> bytes_;
};

// Reads what a Packer wrote, in the same order. Throws std::runtime_error past the end.
class Unpacker {
 public:
  explicit Unpacker(const std::vector<char>& bytes) : bytes_(bytes) {}
  template <typename T>
  T get() {
    T value;
    std::memcpy(&value, take(sizeof(T)), sizeof(T));
    return value;
  }
  std::vector<double> get_doubles() {
    std::vector<double> values(get<std::uint32_t>());
    if (!values.empty()) std::memcpy(values.data(), take(values.size() * sizeof(double)), values.size() * sizeof(double));
    return values;
  }
  std::string get_text() {
    const std::size_t n = get<std::uint32_t>();
    const char* p = take(n);
    return std::string(p, p + n);
  }

 private:
  const char* take(std::size_t n) {
    if (bytes_.size() - at_ < n) throw std::runtime_error("a malformed message between MPI ranks");
    const char* p = bytes_.data() + at_;
    at_ += n;
    return p;
  }
  const std::vector<char>& bytes_;
  std::size_t at_ = 0;
};

struct Message {
  int tag = 0, source = -1;
  std::vector<char> bytes;
};

void send(int destination, Tag tag, const Packer& packer, long long* bytes_sent = nullptr) {
  const std::vector<char>& b = packer.bytes();
  MPI_Send(b.data(), static_cast<int>(b.size()), MPI_BYTE, destination, tag, MPI_COMM_WORLD);
  if (bytes_sent) *bytes_sent += static_cast<long long>(b.size());
}

// Receives a message from `source` (MPI_ANY_SOURCE: any) with `tag` (MPI_ANY_TAG: any) if
// one has arrived.
bool receive_if_any(int source, Message* m, int tag = MPI_ANY_TAG) {
  int arrived = 0;
  MPI_Status status;
  MPI_Iprobe(source, tag, MPI_COMM_WORLD, &arrived, &status);
  if (!arrived) return false;
  int count = 0;
  MPI_Get_count(&status, MPI_BYTE, &count);
  m->bytes.resize(static_cast<std::size_t>(count));
  m->tag = status.MPI_TAG;
  m->source = status.MPI_SOURCE;
  MPI_Recv(m->bytes.data(), count, MPI_BYTE, m->source, m->tag, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  return true;
}

// The pause between polls: a yield of the core (spinning) for `spin` after the last message,
// or whenever the caller says its core is free; otherwise a sleep of 5 us, doubling up to
// kMaxPollSleep. reset() when a message arrives.
class PollSleep {
 public:
  explicit PollSleep(std::chrono::microseconds spin = std::chrono::microseconds(0)) : spin_(spin) {}
  void reset() {
    sleep_ = std::chrono::microseconds(5);
    last_ = std::chrono::steady_clock::now();
  }
  void sleep(bool spin_now = false) {
    if (spin_now || (spin_.count() > 0 && std::chrono::steady_clock::now() - last_ < spin_)) {
      std::this_thread::yield();
      return;
    }
    std::this_thread::sleep_for(sleep_);
    sleep_ = std::min(sleep_ * 2, std::chrono::duration_cast<std::chrono::microseconds>(kMaxPollSleep));
  }

 private:
  std::chrono::microseconds sleep_{5};
  std::chrono::microseconds spin_;
  std::chrono::steady_clock::time_point last_ = std::chrono::steady_clock::now();
};

std::string host_name() {
  char name[MPI_MAX_PROCESSOR_NAME];
  int length = 0;
  MPI_Get_processor_name(name, &length);
  return std::string(name, static_cast<std::size_t>(length));
}

// The layout line: ranks, hosts, evaluation threads in all and per rank (runs of three or
// more equal counts as "N x T"), and whether rank 0 only dispatches and how many node leaders
// there are.
std::string layout_text(const std::vector<int>& threads_per_rank,
                        const std::vector<std::string>& hosts, int leaders) {
  const std::set<std::string> distinct(hosts.begin(), hosts.end());
  std::string per_rank;
  int total = 0;
  for (std::size_t r = 0; r < threads_per_rank.size();) {
    std::size_t run = 1;
    while (r + run < threads_per_rank.size() && threads_per_rank[r + run] == threads_per_rank[r])
      ++run;
    const std::string t = std::to_string(threads_per_rank[r]);
    const std::string counts = run >= 3   ? std::to_string(run) + " x " + t
                               : run == 2 ? t + ", " + t
                                          : t;
    per_rank += (per_rank.empty() ? "" : ", ") + counts;
    total += threads_per_rank[r] * static_cast<int>(run);
    r += run;
  }
  return std::to_string(threads_per_rank.size()) + " MPI ranks on " +
         std::to_string(distinct.size()) + (distinct.size() == 1 ? " host, " : " hosts, ") +
         std::to_string(total) + " evaluation threads (per rank: " + per_rank + ")" +
         (threads_per_rank[0] == 0 ? "; rank 0 dispatches only" : "") +
         (leaders > 0
              ? "; node leaders, each spreading its node's chunks: " + std::to_string(leaders)
              : "");
}

// The results of designs [first, first + n) of a chunk, as a result message, with how long
// the worker had waited for the chunk since it sent its previous results and how long it took
// to evaluate it (wall time).
Packer result_message(std::uint64_t first, const std::vector<opt::Evaluation>& results,
                      const std::vector<double>& seconds, double waited_seconds,
                      double evaluating_seconds) {
  Packer p;
  p.put(waited_seconds);
  p.put(evaluating_seconds);
  p.put(first);
  p.put(static_cast<std::uint64_t>(results.size()));
  for (std::size_t i = 0; i < results.size(); ++i) {
    p.put(static_cast<std::uint8_t>(results[i].ok));
    p.put(seconds[i]);
    p.put_doubles(results[i].objectives);
    p.put_doubles(results[i].constraints);
    p.put_text(results[i].failure);
  }
  return p;
}

}  // namespace

// One rank a dispatcher talks to: its world rank and the threads it evaluates a chunk on
// (a node leader: its node's workers' threads together).
struct DispatchTarget {
  int rank = 0;
  int threads = 0;
};

// Spreads each batch it is given over its targets (chunks by message) and this process's own
// threads (a runner thread taking chunks from the same batch) until none is left: the guided
// self-scheduling of cluster.hpp. Rank 0 has one over the workers it talks to (node leaders
// and workers outside a group); a node leader has one over the other workers of its node.
// Only the calling thread uses MPI.
class ChunkDispatcher {
 public:
  // `local`: this process's evaluator (null: it evaluates nothing, only dispatches).
  // `stats`: where the batches' figures add up (rank 0's; a leader's own are not reported).
  // `on_message`: called on any message other than results during a batch (rank 0: stop
  // requests); null when only results are received (a leader).
  ChunkDispatcher(std::vector<DispatchTarget> targets, std::unique_ptr<opt::BatchEvaluator> local,
                  ClusterStatistics* stats, std::function<void(const Message&)> on_message,
                  std::function<void()> on_dispatched)
      : targets_(std::move(targets)),
        local_(std::move(local)),
        local_threads_(local_ ? local_->threads() : 0),
        stats_(stats),
        on_message_(std::move(on_message)),
        on_dispatched_(std::move(on_dispatched)),
        awaiting_first_(targets_.size(), false),
        sent_at_(targets_.size()),
        work_in_flight_(targets_.size()) {
    total_threads_ = local_threads_;
    for (std::size_t i = 0; i < targets_.size(); ++i) {
      const auto rank = static_cast<std::size_t>(targets_[i].rank);
      if (index_of_.size() <= rank) index_of_.resize(rank + 1, -1);
      index_of_[rank] = static_cast<int>(i);
      total_threads_ += targets_[i].threads;
    }
  }

  // The evaluations of `xs` in order (and each one's evaluation time in `seconds` when not
  // null), whichever rank evaluated them. Throws std::runtime_error on a malformed or
  // unexpected message, or what `on_message` throws, once every chunk sent has come back
  // or the failure ends the wait.
  std::vector<opt::Evaluation> evaluate(const std::vector<std::vector<double>>& xs,
                                        std::vector<double>* seconds) {
    const auto started = std::chrono::steady_clock::now();
    std::vector<opt::Evaluation> out(xs.size());
    std::vector<double> times(xs.size(), 0.0);
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      xs_ = &xs;
      next_ = 0;
    }
    const auto seconds_since = [](std::chrono::steady_clock::time_point t) {
      return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
    };
    std::string failure;
    int outstanding = 0;
    try {
      std::fill(awaiting_first_.begin(), awaiting_first_.end(), true);
      for (int round = 0; round < kChunksInFlight; ++round)
        for (std::size_t w = 0; w < targets_.size(); ++w) {
          if (round == 0) sent_at_[w] = std::chrono::steady_clock::now();
          outstanding += send_chunk(w) ? 1 : 0;
        }
    } catch (const std::exception& e) {
      failure = e.what();
    }
    stats_->dispatch_seconds += seconds_since(started);
    if (local_) runner_.start([this, &out, &times] { evaluate_local_chunks(out, times); });
    if (on_dispatched_) on_dispatched_();
    PollSleep poll;
    Message m;
    // A leader listens for results only: what rank 0 sends it meanwhile waits for its serve loop.
    const int tag = on_message_ ? MPI_ANY_TAG : kResult;
    while (outstanding > 0 && failure.empty()) {
      const auto polled = std::chrono::steady_clock::now();
      if (!receive_if_any(MPI_ANY_SOURCE, &m, tag)) {
        poll.sleep(runner_.idle());  // spinning once the runner's core is free (always without one)
        continue;
      }
      poll.reset();
      stats_->bytes_received += static_cast<long long>(m.bytes.size());
      try {
        if (m.tag == kResult) {
          --outstanding;
          const auto source = static_cast<std::size_t>(m.source);
          const int index = source < index_of_.size() ? index_of_[source] : -1;
          if (index < 0)
            throw std::runtime_error("rank " + std::to_string(m.source) +
                                     " sent results it was not given");
          const auto w = static_cast<std::size_t>(index);
          const StoredChunk chunk = store_results(m, out, times);
          work_in_flight_[w].pop_front();
          if (awaiting_first_[w]) {
            stats_->first_round_trip_seconds +=
                seconds_since(sent_at_[w]) - chunk.evaluating_seconds;
            ++stats_->first_chunks;
            awaiting_first_[w] = false;
          } else {
            stats_->worker_wait_seconds += chunk.waited_seconds;
          }
          outstanding += send_chunk(w) ? 1 : 0;
        } else {
          on_message_(m);
        }
      } catch (const std::exception& e) {
        failure = e.what();
      }
      stats_->dispatch_seconds +=
          seconds_since(polled);  // the receive, the unpacking, the next send
    }
    runner_.wait();  // it holds pointers into this batch until it has left it
    xs_ = nullptr;
    if (!failure.empty()) throw std::runtime_error(failure);
    if (seconds) *seconds = std::move(times);
    return out;
  }

 private:
  // The next chunk for a rank with `threads` threads: [first, first + count), count 0 when
  // the batch is taken; a multiple of `threads` designs while that many remain (the rank
  // evaluates a chunk on its threads at once). Called with mutex_ held.
  std::pair<std::size_t, std::size_t> take_chunk(int threads) {
    const std::size_t remaining = xs_->size() - next_;
    if (remaining == 0) return {next_, 0};
    const auto t = static_cast<std::size_t>(threads), total = static_cast<std::size_t>(total_threads_);
    const std::size_t share = (remaining * t + 2 * total - 1) / (2 * total);
    const std::size_t count = std::min(remaining, (share + t - 1) / t * t);  // whole rounds of its threads
    const std::size_t first = next_;
    next_ += count;
    return {first, count};
  }

  // Sends target `w` its next chunk; false when none was sent: the batch is taken, or `w`
  // has a chunk in flight and fewer designs remain than the dispatcher has threads (queued
  // behind a busy worker they could keep another rank idle).
  bool send_chunk(std::size_t w) {
    std::pair<std::size_t, std::size_t> chunk;
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      const bool busy = !work_in_flight_[w].empty();
      if (busy && xs_->size() - next_ < static_cast<std::size_t>(total_threads_)) return false;
      chunk = take_chunk(targets_[w].threads);
    }
    if (chunk.second == 0) return false;
    Packer work;
    work.put(static_cast<std::uint64_t>(chunk.first));
    work.put(static_cast<std::uint64_t>(chunk.second));
    for (std::size_t i = chunk.first; i < chunk.first + chunk.second; ++i) work.put_doubles((*xs_)[i]);
    // Sent without waiting (a large chunk waits for its worker to finish the one before); the
    // buffer is kept until the chunk's results arrive, which says the send is complete
    // (MPI_Request_free, MPI 3.1 section 3.7.3).
    std::deque<std::vector<char>>& queued = work_in_flight_[w];
    queued.push_back(work.take());
    MPI_Request request;
    MPI_Isend(queued.back().data(), static_cast<int>(queued.back().size()), MPI_BYTE,
              targets_[w].rank, kWork, MPI_COMM_WORLD, &request);
    MPI_Request_free(&request);
    stats_->bytes_sent += static_cast<long long>(queued.back().size());
    ++stats_->chunks;
    stats_->designs_remote += static_cast<long long>(chunk.second);
    return true;
  }

  struct StoredChunk {
    std::size_t first = 0, count = 0;
    double waited_seconds = 0.0;      // by the worker, for the chunk
    double evaluating_seconds = 0.0;  // the worker's wall time on it
  };

  // Places a result message's evaluations at their indices.
  static StoredChunk store_results(const Message& m, std::vector<opt::Evaluation>& out,
                                   std::vector<double>& times) {
    Unpacker in(m.bytes);
    const auto waited = in.get<double>(), evaluating = in.get<double>();
    const auto first = in.get<std::uint64_t>(), count = in.get<std::uint64_t>();
    if (first + count > out.size()) throw std::runtime_error("a result message beyond its batch");
    for (std::uint64_t i = first; i < first + count; ++i) {
      opt::Evaluation& e = out[i];
      e.ok = in.get<std::uint8_t>() != 0;
      times[i] = in.get<double>();
      e.objectives = in.get_doubles();
      e.constraints = in.get_doubles();
      e.failure = in.get_text();
    }
    return {first, count, waited, evaluating};
  }

  // This process's share of the batch in flight, on the runner (it calls no MPI): chunks
  // until none is left, their results placed in `out` and `times`.
  void evaluate_local_chunks(std::vector<opt::Evaluation>& out, std::vector<double>& times) {
    for (;;) {
      std::pair<std::size_t, std::size_t> chunk;
      {
        const std::lock_guard<std::mutex> lock(mutex_);
        chunk = take_chunk(local_threads_);
      }
      if (chunk.second == 0) return;
      const auto begin = xs_->begin() + static_cast<std::ptrdiff_t>(chunk.first);
      const std::vector<std::vector<double>> xs(begin, begin + static_cast<std::ptrdiff_t>(chunk.second));
      std::vector<double> seconds;
      std::vector<opt::Evaluation> results = local_->evaluate(xs, &seconds);
      for (std::size_t i = 0; i < chunk.second; ++i) {
        out[chunk.first + i] = std::move(results[i]);
        times[chunk.first + i] = seconds[i];
      }
    }
  }

  const std::vector<DispatchTarget> targets_;
  const std::unique_ptr<opt::BatchEvaluator> local_;
  const int local_threads_;
  int total_threads_ = 0;
  ClusterStatistics* const stats_;
  const std::function<void(const Message&)> on_message_;
  const std::function<void()> on_dispatched_;  // called once each batch's first chunks are out
  // Per world rank up to the last target's: its index in targets_, or -1.
  std::vector<int> index_of_;
  std::vector<bool> awaiting_first_;           // per target: no result of this batch has come yet
  std::vector<std::chrono::steady_clock::time_point>
      sent_at_;  // per target: its first chunk's sending
  std::vector<std::deque<std::vector<char>>> work_in_flight_;  // per target: its chunks' messages
  std::mutex mutex_;  // guards the batch's designs and the next one to take (the runner takes too)
  const std::vector<std::vector<double>>* xs_ = nullptr;
  std::size_t next_ = 0;           // the first design not yet taken
  detail::BackgroundTask runner_;  // this process's share of each batch; last: it ends first
};

// Rank 0's evaluator: starts the workers on the run, forms the node groups, and spreads each
// batch with a ChunkDispatcher over the workers it talks to and its own threads.
class ClusterEvaluator final : public opt::Evaluator {
 public:
  ClusterEvaluator(Cluster& cluster, const opt::Problem& problem, int threads,
                   int requested_threads, const std::string& run_dir,
                   const std::string& config_hash, std::function<void()> on_dispatched)
      : cluster_(cluster), problem_(problem) {
    std::vector<int> threads_per_rank(static_cast<std::size_t>(cluster.size()), 0);
    std::vector<std::string> hosts(threads_per_rank.size());
    threads_per_rank[0] = threads;
    hosts[0] = host_name();
    start_workers(requested_threads, run_dir, config_hash, threads_per_rank, hosts);
    std::vector<DispatchTarget> targets = form_groups(threads_per_rank, hosts);
    dispatcher_.emplace(
        std::move(targets),
        threads > 0 ? std::make_unique<opt::BatchEvaluator>(problem, threads) : nullptr,
        &cluster.statistics_, [this](const Message& m) { take_stop_request(m, "during a batch"); },
        std::move(on_dispatched));
  }

  const opt::Problem& problem() const override { return problem_; }

  std::vector<opt::Evaluation> evaluate(const std::vector<std::vector<double>>& xs,
                                        std::vector<double>* seconds) const override {
    const std::lock_guard<std::mutex> one_batch(serial_);
    const auto started = std::chrono::steady_clock::now();
    ClusterStatistics& stats = cluster_.statistics_;
    if (batches_ > 0) {
      const double between = std::chrono::duration<double>(started - last_batch_end_).count();
      stats.between_batches_seconds += between;
      if (batches_ == 1) stats.first_between_seconds += between;
    }
    ++batches_;
    std::vector<opt::Evaluation> out = dispatcher_->evaluate(xs, seconds);
    Message m;
    while (receive_if_any(MPI_ANY_SOURCE, &m)) {  // stop requests sent since the last result
      stats.bytes_received += static_cast<long long>(m.bytes.size());
      take_stop_request(m, "between batches");
    }
    ++stats.batches;
    stats.designs += static_cast<long long>(xs.size());
    stats.batch_seconds +=
        std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    last_batch_end_ = std::chrono::steady_clock::now();
    return out;
  }

 private:
  // Sends `start` to every worker and waits for all their answers: each one's threads and
  // host (`threads_per_rank`, `hosts`, indexed by rank).
  void start_workers(int requested_threads, const std::string& run_dir,
                     const std::string& config_hash, std::vector<int>& threads_per_rank,
                     std::vector<std::string>& hosts) {
    Packer start;
    start.put_text(std::filesystem::absolute(run_dir).string());
    start.put_text(config_hash);
    start.put(static_cast<std::int32_t>(requested_threads));
    ClusterStatistics& stats = cluster_.statistics_;
    for (int w = 1; w < cluster_.size(); ++w) send(w, kStart, start, &stats.bytes_sent);
    std::string failures;
    int answers = 0;
    PollSleep poll;
    Message m;
    while (answers < cluster_.size() - 1) {
      if (!receive_if_any(MPI_ANY_SOURCE, &m)) {
        poll.sleep();
        continue;
      }
      poll.reset();
      stats.bytes_received += static_cast<long long>(m.bytes.size());
      Unpacker in(m.bytes);
      if (m.tag == kReady) {
        threads_per_rank[static_cast<std::size_t>(m.source)] = in.get<std::int32_t>();
        hosts[static_cast<std::size_t>(m.source)] = in.get_text();
        ++answers;
      } else if (m.tag == kFailed) {
        const std::string host = in.get_text();
        failures += "\n  rank " + std::to_string(m.source) + " on " + host + ": " + in.get_text();
        ++answers;
      } else if (m.tag == kStopRequest) {
        note_stop_request(m);
      }
    }
    if (!failures.empty())
      throw std::runtime_error(
          "workers could not join the run (the run directory must be on a filesystem "
          "every node sees):" +
          failures);
  }

  // The workers rank 0 talks to. With node groups (Cluster::Grouping), the workers of each
  // host with two or more of them are one group: its lowest rank leads it (a lead message
  // gives it the others and their threads) and takes the group's chunks, which it spreads
  // over them and its own threads but one; rank 0 talks to the leaders and to the workers
  // alone on their host. Sets the layout (a leader's count: the threads it evaluates on).
  std::vector<DispatchTarget> form_groups(std::vector<int> threads_per_rank,
                                          const std::vector<std::string>& hosts) {
    const int workers = cluster_.size() - 1;
    const bool grouped = groups_by_node(cluster_.grouping_, workers);
    std::map<std::string, std::vector<int>> by_host;  // worker ranks, ascending
    for (int w = 1; w < cluster_.size(); ++w)
      by_host[hosts[static_cast<std::size_t>(w)]].push_back(w);
    std::vector<DispatchTarget> targets;
    int leaders = 0;
    for (int w = 1; w < cluster_.size(); ++w) {
      const std::vector<int>& group = by_host[hosts[static_cast<std::size_t>(w)]];
      if (!grouped || group.size() == 1) {
        targets.push_back({w, threads_per_rank[static_cast<std::size_t>(w)]});
        continue;
      }
      if (group.front() != w) continue;  // a member: its leader takes its chunks
      Packer lead;
      lead.put(static_cast<std::uint32_t>(group.size() - 1));
      int& leader_threads = threads_per_rank[static_cast<std::size_t>(w)];
      leader_threads = std::max(0, leader_threads - 1);  // its main thread keeps a core
      int group_threads = leader_threads;
      for (std::size_t k = 1; k < group.size(); ++k) {
        const int t = threads_per_rank[static_cast<std::size_t>(group[k])];
        lead.put(static_cast<std::int32_t>(group[k]));
        lead.put(static_cast<std::int32_t>(t));
        group_threads += t;
      }
      send(w, kLead, lead, &cluster_.statistics_.bytes_sent);
      targets.push_back({w, group_threads});
      ++leaders;
    }
    cluster_.layout_ = layout_text(threads_per_rank, hosts, leaders);
    return targets;
  }

  // Notes `m` as a stop request; throws std::runtime_error for any other message (`when`:
  // where it came).
  void take_stop_request(const Message& m, const char* when) const {
    if (m.tag != kStopRequest)
      throw std::runtime_error("rank " + std::to_string(m.source) +
                               " sent an unexpected message (tag " + std::to_string(m.tag) + ") " +
                               when);
    note_stop_request(m);
  }

  void note_stop_request(const Message& m) const {
    Unpacker in(m.bytes);
    int expected = 0;
    cluster_.stop_signal_->compare_exchange_strong(expected, in.get<std::int32_t>());
  }

  Cluster& cluster_;
  const opt::Problem& problem_;
  mutable std::optional<ChunkDispatcher> dispatcher_;
  mutable std::mutex serial_;  // one batch at a time
  mutable std::chrono::steady_clock::time_point last_batch_end_;
  mutable long long batches_ = 0;  // evaluated by this evaluator (one session)
};

Cluster::Cluster(int* argc, char*** argv, std::atomic<int>* stop_signal) : stop_signal_(stop_signal) {
  if (!launched_by_mpi()) return;
  int provided = 0;
  MPI_Init_thread(argc, argv, MPI_THREAD_FUNNELED, &provided);
  joined_ = true;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
  if (provided < MPI_THREAD_FUNNELED && size_ > 1 && rank_ == 0)
    throw std::runtime_error("the MPI library does not allow threads (MPI_THREAD_FUNNELED)");
}

Cluster::~Cluster() {
  if (joined_) MPI_Finalize();
}

std::unique_ptr<opt::Evaluator> Cluster::evaluator(const opt::Problem& problem, int threads,
                                                   int requested_threads,
                                                   const std::string& run_dir,
                                                   const std::string& config_hash,
                                                   std::function<void()> on_dispatched) {
  if (size_ == 1) return std::make_unique<opt::BatchEvaluator>(problem, threads);
  return std::make_unique<ClusterEvaluator>(*this, problem, threads, requested_threads, run_dir,
                                            config_hash, std::move(on_dispatched));
}

int Cluster::serve() {
  std::unique_ptr<detail::RunFiles> files;
  // Over files->problem(), destroyed first: this worker's threads, and as a node leader the
  // dispatcher over its group that holds them instead.
  std::unique_ptr<opt::BatchEvaluator> evaluator;
  ClusterStatistics group_statistics;  // a leader's own figures: not reported
  std::optional<ChunkDispatcher> group;
  bool forwarded = false;
  PollSleep poll(kWorkerSpin);
  Message m;
  auto idle_since = std::chrono::steady_clock::now();  // when this worker last sent anything
  for (;;) {
    if (!forwarded && stop_signal_->load() != 0) {
      Packer stop;
      stop.put(static_cast<std::int32_t>(stop_signal_->load()));
      send(0, kStopRequest, stop);
      forwarded = true;
    }
    // From rank 0 (start, lead, work, end) or, for a group's member, work from its leader.
    if (!receive_if_any(MPI_ANY_SOURCE, &m)) {
      poll.sleep();
      continue;
    }
    poll.reset();
    Unpacker in(m.bytes);
    if (m.tag == kEnd) return in.get<std::int32_t>();
    if (m.tag == kStart) {
      const std::string dir = in.get_text(), hash = in.get_text();
      const int requested = in.get<std::int32_t>();
      try {
        group.reset();
        evaluator.reset();
        files = std::make_unique<detail::RunFiles>(dir);
        if (files->config_hash() != hash)
          throw std::runtime_error(dir + "/run.yaml and base_design.yaml differ from rank 0's");
        const int threads = evaluation_threads(requested, files->config().threads);
        evaluator = std::make_unique<opt::BatchEvaluator>(files->problem(), threads);
        Packer ready;
        ready.put(static_cast<std::int32_t>(threads));
        ready.put_text(host_name());
        send(0, kReady, ready);
        poll.reset();
        idle_since = std::chrono::steady_clock::now();
      } catch (const std::exception& e) {
        Packer failed;
        failed.put_text(host_name());
        failed.put_text(e.what());
        send(0, kFailed, failed);
      }
    } else if (m.tag == kLead && evaluator) {
      std::vector<DispatchTarget> members(in.get<std::uint32_t>());
      for (DispatchTarget& member : members) {
        member.rank = in.get<std::int32_t>();
        member.threads = in.get<std::int32_t>();
      }
      // Its threads but one evaluate; its main thread, which dispatches, keeps the last core
      // (as rank 0's does with --rank0-threads T - 1), so that it answers its group at once.
      const int own = evaluator->threads() - 1;
      evaluator.reset();
      group.emplace(
          std::move(members),
          own > 0 ? std::make_unique<opt::BatchEvaluator>(files->problem(), own) : nullptr,
          &group_statistics, nullptr, nullptr);
    } else if (m.tag == kWork && (evaluator || group)) {
      const double waited = std::chrono::duration<double>(std::chrono::steady_clock::now() - idle_since).count();
      const auto first = in.get<std::uint64_t>(), count = in.get<std::uint64_t>();
      std::vector<std::vector<double>> xs(count);
      for (auto& x : xs) x = in.get_doubles();
      std::vector<double> seconds;
      const auto evaluating_from = std::chrono::steady_clock::now();
      const std::vector<opt::Evaluation> results =
          group ? group->evaluate(xs, &seconds) : evaluator->evaluate(xs, &seconds);
      const double evaluating =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - evaluating_from).count();
      send(m.source, kResult, result_message(first, results, seconds, waited, evaluating));
      poll.reset();  // the next chunk, or the next batch, follows soon
      idle_since = std::chrono::steady_clock::now();
    }
  }
}

void Cluster::release_workers(int exit_code) {
  if (!joined_ || rank_ != 0 || released_) return;
  released_ = true;
  Packer end;
  end.put(static_cast<std::int32_t>(exit_code));
  for (int w = 1; w < size_; ++w) send(w, kEnd, end, &statistics_.bytes_sent);
}

#else  // built without MPI: a cluster of one

Cluster::Cluster(int*, char***, std::atomic<int>* stop_signal) : stop_signal_(stop_signal) {
  const int size = environment_number({"OMPI_COMM_WORLD_SIZE", "PMI_SIZE"});
  if (launched_by_mpi() && size > 1)
    throw std::runtime_error("this flapir was built without MPI and cannot share a run with the rest of this "
                             "MPI job of " + std::to_string(size) +
                             " processes: rebuild it with libopenmpi-dev installed, or run one process");
}

Cluster::~Cluster() = default;

std::unique_ptr<opt::Evaluator> Cluster::evaluator(const opt::Problem& problem, int threads, int,
                                                   const std::string&, const std::string&,
                                                   std::function<void()>) {
  return std::make_unique<opt::BatchEvaluator>(problem, threads);
}

int Cluster::serve() { return 0; }

void Cluster::release_workers(int) {}

#endif

}  // namespace flapir::run
