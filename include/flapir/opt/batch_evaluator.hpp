// Evaluates a batch of design vectors on worker threads; results come back in input order and
// do not depend on the number of threads.
#pragma once

#include <vector>

#include "flapir/opt/problem.hpp"

namespace flapir::opt {

class BatchEvaluator {
 public:
  // `threads` >= 1 workers (the calling thread is one of them).
  BatchEvaluator(const Problem& problem, int threads);
  // Evaluates every x with evaluate_safely() and returns the results in the same order, with
  // the wall time of each evaluation in seconds in `seconds` (resized).
  std::vector<Evaluation> evaluate(const std::vector<std::vector<double>>& xs,
                                   std::vector<double>* seconds = nullptr) const;
  const Problem& problem() const { return problem_; }
  int threads() const { return threads_; }

 private:
  const Problem& problem_;
  int threads_;
};

}  // namespace flapir::opt
