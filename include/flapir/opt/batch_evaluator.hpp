// Evaluates a batch of design vectors on a pool of worker threads created once (with the
// evaluator) and reused for every batch; results come back in input order and do not depend
// on the number of threads. A batch whose evaluations are expected (from the previous batch's
// mean time) to take less than kHandOverSeconds in all runs on the calling thread alone: on a
// cheap objective, waking the workers would cost more than they save.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <thread>
#include <vector>

#include "flapir/opt/evaluator.hpp"
#include "flapir/opt/problem.hpp"

namespace flapir::opt {

class BatchEvaluator final : public Evaluator {
 public:
  static constexpr double kHandOverSeconds = 100e-6;

  // `threads` >= 1 workers (the calling thread is one of them; threads - 1 are started here
  // and wait for batches until the evaluator is destroyed).
  BatchEvaluator(const Problem& problem, int threads);
  ~BatchEvaluator();
  BatchEvaluator(const BatchEvaluator&) = delete;
  BatchEvaluator& operator=(const BatchEvaluator&) = delete;

  // As Evaluator::evaluate.
  std::vector<Evaluation> evaluate(const std::vector<std::vector<double>>& xs,
                                   std::vector<double>* seconds = nullptr) const override;
  const Problem& problem() const override { return problem_; }
  int threads() const { return threads_; }

 private:
  // The batch in flight: workers take the next index from `next` and write into its slot.
  struct Batch {
    const std::vector<std::vector<double>>* xs = nullptr;
    std::vector<Evaluation>* out = nullptr;
    std::vector<double>* times = nullptr;
  };
  // Evaluates indices of `batch` until none is left; returns how many it evaluated.
  std::size_t work(const Batch& batch) const;
  void worker_loop();

  const Problem& problem_;
  int threads_;
  mutable std::mutex serial_;  // one batch at a time
  mutable std::atomic<std::size_t> next_{0};  // the next index of the batch to evaluate
  mutable double seconds_per_evaluation_ = -1.0;  // the last batch's mean on the calling thread (< 0: none yet)
  mutable std::mutex mutex_;   // guards the fields below
  mutable std::condition_variable wake_, done_;
  mutable Batch batch_;
  mutable std::uint64_t batch_number_ = 0;  // incremented per batch; workers wait for a change
  mutable std::size_t busy_ = 0;            // workers not yet done with the current batch
  bool stopping_ = false;
  std::vector<std::thread> workers_;
};

}  // namespace flapir::opt
