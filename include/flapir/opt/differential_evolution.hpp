// Differential Evolution (Storn & Price 1997) with self-adaptive F and CR (jDE), feasibility
// rules for constraints, and GDE3 selection for more than one objective.
//
// References
//  [1] R. Storn, K. Price, "Differential evolution - a simple and efficient heuristic for global
//      optimization over continuous spaces", J. Global Optimization 11, 1997.
//  [2] J. Brest, S. Greiner, B. Boskovic, M. Mernik, V. Zumer, "Self-adapting control
//      parameters in differential evolution", IEEE TEC 10(6), 2006 (jDE).
//  [3] K. Deb, "An efficient constraint handling method for genetic algorithms", CMAME 186,
//      2000 (feasibility rules).
//  [4] S. Kukkonen, J. Lampinen, "GDE3: the third evolution step of generalized differential
//      evolution", IEEE CEC 2005.
//
// Determinism: every random decision for individual i in generation g comes from
// Random(seed, g, i), and a generation's trials are all built before any is evaluated, so a
// run is bit-identical for any thread count and when resumed from any generation's state.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "flapir/opt/batch_evaluator.hpp"
#include "flapir/opt/problem.hpp"
#include "flapir/opt/random.hpp"

namespace flapir::opt {

// Mutation strategies of [1]: v = base + F (differences).
enum class Strategy {
  kRand1,           // x_r1 + F (x_r2 - x_r3)
  kBest1,           // x_best + F (x_r1 - x_r2)
  kCurrentToBest1,  // x_i + F (x_best - x_i) + F (x_r1 - x_r2)
  kRand2,           // x_r1 + F (x_r2 - x_r3) + F (x_r4 - x_r5)
};
enum class Crossover { kBinomial, kExponential };

// Largest population or archive accepted (a million members would take gigabytes).
inline constexpr int kMaxPopulation = 100000;

// Settings with defaults; validate() says what is wrong.
struct DeSettings {
  Strategy strategy = Strategy::kRand1;
  Crossover crossover = Crossover::kBinomial;
  int population = 0;        // 0: 10 x dimension (at least 8)
  double f = 0.5;            // differential weight (initial value when self-adaptive)
  double cr = 0.9;           // crossover rate (initial value when self-adaptive)
  bool self_adaptive = true; // jDE [2]: tau1 = tau2 = 0.1, F in [0.1, 1], CR in [0, 1]
  int max_generations = 100;      // 0: no limit (another stopping rule is then required)
  long long max_evaluations = 0;  // 0: no budget; else stop before exceeding it
  double tolerance = 0.0;    // single objective: stop when the feasible population's spread of
                             // the objective is <= tolerance (0: never)
  std::uint64_t seed = 1;
  int archive_capacity = 0;  // several objectives: non-dominated archive size (0: 2 x population)

  // Empty when valid, else a message that starts with the field at fault (e.g. "population").
  std::string validate() const;
};

// One member of the population.
struct Individual {
  std::vector<double> x;
  Evaluation evaluation;
  double f = 0.5, cr = 0.9;  // its jDE parameters
};

// The whole state of a run after a generation: enough to continue it exactly.
struct DeState {
  int generation = 0;             // generations completed (0 = initial population)
  long long evaluations = 0;
  std::vector<Individual> population;
  std::vector<Individual> archive;  // several objectives: non-dominated feasible designs
  std::string stop_reason;          // empty while running
};

// Everything evaluated in one generation (for logs).
struct GenerationRecord {
  std::vector<std::vector<double>> x;
  std::vector<Evaluation> evaluations;
  std::vector<double> seconds;
};

class DifferentialEvolution {
 public:
  // Throws std::invalid_argument when the settings or the problem's bounds are invalid.
  DifferentialEvolution(const Problem& problem, DeSettings settings);

  // Random initial population (generation 0), evaluated.
  DeState initialise(const BatchEvaluator& evaluator, GenerationRecord* record = nullptr) const;
  // One generation: trials from the state, evaluated as a batch, then selection. Sets
  // stop_reason when a stopping rule is met afterwards.
  void step(DeState& state, const BatchEvaluator& evaluator,
            GenerationRecord* record = nullptr) const;
  // Runs generations until a stopping rule holds.
  DeState run(const BatchEvaluator& evaluator) const;

  // Index of the best member by the feasibility rules (single objective), or of a member of
  // the first front (several objectives).
  std::size_t best_index(const DeState& state) const;
  // Why the run should stop now (empty: go on).
  std::string stop_reason(const DeState& state) const;
  const DeSettings& settings() const { return s_; }
  int population_size() const { return population_; }

 private:
  std::vector<double> trial(const DeState& state, std::size_t i, std::size_t best, double f,
                            double cr, Random& rng) const;
  void round_integers(std::vector<double>& x) const;
  void update_archive(DeState& state, const std::vector<Individual>& candidates) const;

  const Problem& problem_;
  DeSettings s_;
  std::vector<double> lo_, hi_;
  std::vector<bool> integer_;
  int population_;
};

// a is better than b by the feasibility rules [3]: feasible beats infeasible, smaller
// violation between infeasible ones, smaller first objective between feasible ones.
bool better(const Evaluation& a, const Evaluation& b);

}  // namespace flapir::opt
