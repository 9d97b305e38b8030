// Parallel batch evaluation on a persistent pool (cheap batches on the calling thread alone,
// see batch_evaluator.hpp): a batch is published under the mutex with a
// new batch number, the workers and the calling thread take the next index from an atomic
// counter and write into that index's slot (so the output order, and every value, is
// independent of scheduling), and the caller waits until every worker has left the batch.
#include "flapir/opt/batch_evaluator.hpp"

#include <stdexcept>

namespace flapir::opt {

BatchEvaluator::BatchEvaluator(const Problem& problem, int threads)
    : problem_(problem), threads_(threads) {
  if (threads < 1) throw std::invalid_argument("threads must be >= 1");
  workers_.reserve(static_cast<std::size_t>(threads - 1));
  for (int t = 1; t < threads; ++t) workers_.emplace_back([this] { worker_loop(); });
}

BatchEvaluator::~BatchEvaluator() {
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  for (std::thread& w : workers_) w.join();
}

void BatchEvaluator::work(const Batch& batch) const {
  const std::size_t n = batch.xs->size();
  for (std::size_t i = next_++; i < n; i = next_++)
    (*batch.out)[i] = evaluate_safely(problem_, (*batch.xs)[i], &(*batch.times)[i]);
}

void BatchEvaluator::worker_loop() {
  std::uint64_t seen = 0;
  for (;;) {
    Batch batch;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      wake_.wait(lock, [&] { return stopping_ || batch_number_ != seen; });
      if (stopping_) return;
      seen = batch_number_;
      batch = batch_;
    }
    work(batch);
    const std::lock_guard<std::mutex> lock(mutex_);
    if (--busy_ == 0) done_.notify_one();
  }
}

std::vector<Evaluation> BatchEvaluator::evaluate(const std::vector<std::vector<double>>& xs,
                                                 std::vector<double>* seconds) const {
  const std::lock_guard<std::mutex> one_batch(serial_);
  std::vector<Evaluation> out(xs.size());
  std::vector<double> times(xs.size(), 0.0);
  const Batch batch{&xs, &out, &times};
  next_ = 0;
  const double expected = seconds_per_evaluation_ * static_cast<double>(xs.size());
  const bool helped = !workers_.empty() && xs.size() > 1 && !(expected >= 0.0 && expected < kHandOverSeconds);
  if (helped) {
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      batch_ = batch;
      busy_ = workers_.size();
      ++batch_number_;
    }
    wake_.notify_all();
  }
  work(batch);
  if (helped) {  // the workers hold pointers into this batch until they have left it
    std::unique_lock<std::mutex> lock(mutex_);
    done_.wait(lock, [&] { return busy_ == 0; });
  }
  if (!xs.empty()) {
    double total = 0.0;
    for (double t : times) total += t;
    seconds_per_evaluation_ = total / static_cast<double>(xs.size());
  }
  if (seconds) *seconds = std::move(times);
  return out;
}

}  // namespace flapir::opt
