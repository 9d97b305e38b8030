// Parallel batch evaluation on a persistent pool (cheap batches on the calling thread alone,
// see batch_evaluator.hpp): a batch is published under the mutex with a
// new batch number, the workers and the calling thread take the next index from an atomic
// counter and write into that index's slot (so the output order, and every value, is
// independent of scheduling), and the caller waits until every worker has left the batch.
#include "flapir/opt/batch_evaluator.hpp"

#include <chrono>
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

std::size_t BatchEvaluator::work(const Batch& batch) const {
  const std::size_t n = batch.xs->size();
  std::size_t done = 0;
  for (std::size_t i = next_++; i < n; i = next_++, ++done)
    (*batch.out)[i] = evaluate_safely(problem_, (*batch.xs)[i], batch.times ? &(*batch.times)[i] : nullptr);
  return done;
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
  std::vector<double> times(seconds ? xs.size() : 0, 0.0);
  const Batch batch{&xs, &out, seconds ? &times : nullptr};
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
  const auto start = std::chrono::steady_clock::now();
  const std::size_t mine = work(batch);
  const double my_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (helped) {  // the workers hold pointers into this batch until they have left it
    std::unique_lock<std::mutex> lock(mutex_);
    done_.wait(lock, [&] { return busy_ == 0; });
  }
  // The mean evaluation time, from the calling thread's own evaluations (all of them when it
  // worked alone; with the workers, its share ran one evaluation after another, the hand-over
  // before it); kept when the workers took every one.
  if (mine > 0) seconds_per_evaluation_ = my_seconds / static_cast<double>(mine);
  if (seconds) *seconds = std::move(times);
  return out;
}

}  // namespace flapir::opt
