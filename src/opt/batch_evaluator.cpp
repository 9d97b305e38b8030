// Parallel batch evaluation: workers take the next index from an atomic counter and write
// into that index's slot, so the output order (and every value) is independent of scheduling.
#include "flapir/opt/batch_evaluator.hpp"

#include <atomic>
#include <stdexcept>
#include <thread>

namespace flapir::opt {

BatchEvaluator::BatchEvaluator(const Problem& problem, int threads)
    : problem_(problem), threads_(threads) {
  if (threads < 1) throw std::invalid_argument("threads must be >= 1");
}

std::vector<Evaluation> BatchEvaluator::evaluate(const std::vector<std::vector<double>>& xs,
                                                 std::vector<double>* seconds) const {
  std::vector<Evaluation> out(xs.size());
  std::vector<double> times(xs.size(), 0.0);
  std::atomic<std::size_t> next{0};
  auto work = [&] {
    for (std::size_t i = next++; i < xs.size(); i = next++)
      out[i] = evaluate_safely(problem_, xs[i], &times[i]);
  };
  const std::size_t helpers =
      std::min<std::size_t>(static_cast<std::size_t>(threads_ - 1), xs.size() > 0 ? xs.size() - 1 : 0);
  std::vector<std::jthread> pool;
  pool.reserve(helpers);
  for (std::size_t t = 0; t < helpers; ++t) pool.emplace_back(work);
  work();
  pool.clear();  // joins
  if (seconds) *seconds = std::move(times);
  return out;
}

}  // namespace flapir::opt
