// How the optimiser has a batch of design vectors evaluated: on this machine's threads
// (BatchEvaluator) or spread over the processes of an MPI job (run::Cluster). Every
// implementation returns, for the same problem and inputs, the same values in the same order,
// so that a run's results do not depend on where its designs were evaluated.
#pragma once

#include <vector>

#include "flapir/opt/problem.hpp"

namespace flapir::opt {

class Evaluator {
 public:
  virtual ~Evaluator() = default;
  // Evaluates every x with evaluate_safely() and returns the results in the same order; when
  // `seconds` is given it receives the wall time of each evaluation (resized to xs.size()).
  // Batches from several threads at once run one after the other.
  virtual std::vector<Evaluation> evaluate(const std::vector<std::vector<double>>& xs,
                                           std::vector<double>* seconds = nullptr) const = 0;
  // The problem evaluated.
  virtual const Problem& problem() const = 0;
};

}  // namespace flapir::opt
