// The persistent evaluation pool: results in input order and identical for any thread count
// over many batches, batches of every size (empty, one design), failures recorded, a cheap
// batch kept on the calling thread and an expensive one shared, and concurrent callers
// served one batch at a time.
#include "flapir/opt/batch_evaluator.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <mutex>
#include <set>
#include <stdexcept>
#include <thread>

namespace flapir::opt {
namespace {

// f(x) = x0 * 3 + x1, optionally busy for `busy` seconds; throws for x0 < 0; records the
// threads it ran on.
class Recording : public Problem {
 public:
  explicit Recording(double busy) : busy_(busy) {}
  std::size_t dimension() const override { return 2; }
  std::vector<double> lower_bounds() const override { return {-1, -1}; }
  std::vector<double> upper_bounds() const override { return {1000, 1000}; }
  std::string name() const override { return "recording"; }
  Evaluation evaluate(const std::vector<double>& x) const override {
    const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(busy_);
    while (std::chrono::steady_clock::now() < until) {
    }
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      threads_.insert(std::this_thread::get_id());
    }
    if (x[0] < 0) throw std::runtime_error("negative");
    Evaluation e;
    e.objectives = {3.0 * x[0] + x[1]};
    return e;
  }
  std::size_t threads_seen() const {
    const std::lock_guard<std::mutex> lock(mutex_);
    return threads_.size();
  }
  void forget() {
    const std::lock_guard<std::mutex> lock(mutex_);
    threads_.clear();
  }

 private:
  double busy_;
  mutable std::mutex mutex_;
  mutable std::set<std::thread::id> threads_;
};

std::vector<std::vector<double>> batch(std::size_t n, int offset) {
  std::vector<std::vector<double>> xs;
  for (std::size_t i = 0; i < n; ++i) xs.push_back({static_cast<double>(i + offset), 0.5});
  return xs;
}

TEST(BatchEvaluator, ResultsInInputOrderForAnyThreadCountOverManyBatches) {
  const Recording p(0.0);
  for (int threads : {1, 2, 3, 8}) {
    const BatchEvaluator eval(p, threads);
    for (int round = 0; round < 2000; ++round) {
      const std::size_t n = static_cast<std::size_t>(round % 7);  // 0 to 6 designs
      std::vector<double> seconds;
      const std::vector<Evaluation> out = eval.evaluate(batch(n, round), &seconds);
      ASSERT_EQ(out.size(), n);
      ASSERT_EQ(seconds.size(), n);
      for (std::size_t i = 0; i < n; ++i)
        ASSERT_EQ(out[i].objectives[0], 3.0 * static_cast<double>(i + round) + 0.5) << threads;
    }
  }
}

TEST(BatchEvaluator, RecordsFailuresAndRejectsNoThreads) {
  const Recording p(0.0);
  const BatchEvaluator eval(p, 2);
  const std::vector<Evaluation> out = eval.evaluate({{-1.0, 0.0}, {2.0, 0.0}});
  EXPECT_FALSE(out[0].ok);
  EXPECT_EQ(out[0].failure, "negative");
  EXPECT_TRUE(out[1].ok);
  EXPECT_THROW(BatchEvaluator(p, 0), std::invalid_argument);
}

// Designs of 2 ms each share the threads; designs of nanoseconds stay on the caller once
// their cost is known (the first batch, of unknown cost, is shared).
TEST(BatchEvaluator, SharesExpensiveBatchesAndKeepsCheapOnesOnTheCaller) {
  Recording slow(2e-3);
  const BatchEvaluator shared(slow, 2);
  for (int round = 0; round < 3; ++round) shared.evaluate(batch(8, 0));
  EXPECT_EQ(slow.threads_seen(), 2u);
  Recording fast(0.0);
  const BatchEvaluator alone(fast, 2);
  alone.evaluate(batch(8, 0));
  fast.forget();
  for (int round = 0; round < 50; ++round) alone.evaluate(batch(8, 0));
  EXPECT_EQ(fast.threads_seen(), 1u);
}

TEST(BatchEvaluator, ConcurrentCallersGetTheirOwnResults) {
  const Recording p(1e-5);
  const BatchEvaluator eval(p, 3);
  auto caller = [&](int offset) {
    for (int round = 0; round < 200; ++round) {
      const std::vector<Evaluation> out = eval.evaluate(batch(5, offset + round));
      for (std::size_t i = 0; i < 5; ++i)
        ASSERT_EQ(out[i].objectives[0], 3.0 * static_cast<double>(i + offset + round) + 0.5);
    }
  };
  std::thread a(caller, 0), b(caller, 500);
  a.join();
  b.join();
}

}  // namespace
}  // namespace flapir::opt
