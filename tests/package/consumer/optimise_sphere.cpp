// FlapIR's optimiser on a problem of the consumer's own: prints the best value found.
#include <cstdio>
#include <vector>

#include "flapir/opt/batch_evaluator.hpp"
#include "flapir/opt/differential_evolution.hpp"

namespace {

class ShiftedSphere : public flapir::opt::Problem {
 public:
  std::size_t dimension() const override { return 4; }
  std::vector<double> lower_bounds() const override { return std::vector<double>(4, -5.0); }
  std::vector<double> upper_bounds() const override { return std::vector<double>(4, 5.0); }
  flapir::opt::Evaluation evaluate(const std::vector<double>& x) const override {
    double sum = 0.0;
    for (double v : x) sum += (v - 1.0) * (v - 1.0);
    return {{sum}, {}, true, ""};
  }
  std::string name() const override { return "shifted sphere"; }
};

}  // namespace

int main() {
  ShiftedSphere problem;
  flapir::opt::DeSettings settings;
  settings.max_evaluations = 4000;
  settings.seed = 5;
  const flapir::opt::DifferentialEvolution de(problem, settings);
  const flapir::opt::BatchEvaluator evaluator(problem, 2);
  const flapir::opt::DeState state = de.run(evaluator);
  const auto& best = state.population[de.best_index(state)];
  std::printf("best %.3e at (%.9f, %.9f, %.9f, %.9f) after %lld evaluations\n",
              best.evaluation.objectives[0], best.x[0], best.x[1], best.x[2], best.x[3], state.evaluations);
  return best.evaluation.objectives[0] < 1e-6 ? 0 : 1;
}
