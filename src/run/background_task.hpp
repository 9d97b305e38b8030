// One task at a time on a thread of its own (internal to the run layer): the run writes a
// generation's logs, checkpoint and results on it while the next generation evaluates, and
// rank 0 of a cluster run evaluates its share of each batch on one while it talks MPI.
#pragma once

#include <condition_variable>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>

namespace flapir::run::detail {

class BackgroundTask {
 public:
  // How the thread is scheduled. kBatch: Linux's SCHED_BATCH (sched(7)), a fair share of the
  // CPU like any thread, but its wake-ups do not preempt the thread running on its core, so
  // that start() does not hand the core to the task at once. For the run's writer: rank 0 of a
  // cluster run, bound to its cores, lost 0.48-0.77 ms per generation of 256 designs in
  // starting its writer (woken, it took the core) before it could send the next batch;
  // 0.19-0.43 ms with kBatch (3 runs each of the population-256 scaling study on 2 ranks).
  // Best effort: if the system refuses it, the thread stays kNormal.
  enum class Scheduling { kNormal, kBatch };

  // Starts the thread, idle.
  explicit BackgroundTask(Scheduling scheduling = Scheduling::kNormal);
  // Lets the task in hand end, then ends the thread; an exception it threw is dropped.
  ~BackgroundTask();
  BackgroundTask(const BackgroundTask&) = delete;
  BackgroundTask& operator=(const BackgroundTask&) = delete;

  // When a task given starts. kOnRelease: at release() (or wait(), or the destructor), so
  // that the thread that gave it keeps its core until then. For the run's writer on rank 0
  // of a cluster run: woken as the generation ends, even a SCHED_BATCH writer now and then
  // took rank 0's core for 0.5-1 ms (the rest of its slice) before the next batch was sent;
  // it is released once the batch is dispatched.
  enum class Start { kNow, kOnRelease };

  // Waits for the task given before, then gives `task` to the thread and returns. When the
  // task before threw, rethrows that (as wait()) and `task` is not started.
  void start(std::function<void()> task, Start when = Start::kNow);
  // Starts a task given with Start::kOnRelease; does nothing otherwise.
  void release();
  // Releases the last task given, returns once it has ended; rethrows the exception it ended
  // with (once).
  void wait();
  // True when no task is in hand (the last one given has ended).
  bool idle();

 private:
  void loop(Scheduling scheduling);

  std::mutex mutex_;
  std::condition_variable wake_, done_;
  std::function<void()> task_;  // set from start() until the task has ended (run in place)
  bool held_ = false;           // task_ waits for release()
  std::exception_ptr failure_;
  bool stopping_ = false;
  std::thread thread_;  // last: started once the members above exist
};

}  // namespace flapir::run::detail
