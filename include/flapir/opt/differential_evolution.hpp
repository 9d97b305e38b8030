// Differential Evolution: L-SHADE (with a non-linear population reduction, the default; or
// as published) and jSO, the success-history DE of the CEC competitions, for one objective;
// the classic DE of Storn & Price with fixed or self-adaptive (jDE) F and CR; for several
// objectives DEMO with hypervolume truncation (the default) and GDE3; feasibility rules for
// constraints in all of them.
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
//  [5] R. Tanabe, A. Fukunaga, "Improving the search performance of SHADE using linear
//      population size reduction", IEEE CEC 2014 (L-SHADE).
//  [6] J. Brest, M. S. Maucec, B. Boskovic, "Single objective real-parameter optimization:
//      algorithm jSO", IEEE CEC 2017.
//  [7] T. Robic, B. Filipic, "DEMO: differential evolution for multiobjective optimization",
//      EMO 2005, LNCS 3410.
//  [8] N. Beume, B. Naujoks, M. Emmerich, "SMS-EMOA: multiobjective selection based on
//      dominated hypervolume", EJOR 181(3), 2007.
//  [9] V. Stanovov, S. Akhmedova, E. Semenkin, "NL-SHADE-RSP algorithm with adaptive archive
//      and selective pressure for CEC 2021 numerical optimization", IEEE CEC 2021 (its
//      non-linear population size reduction).
//
// Determinism: every random decision for individual i in generation g comes from
// Random(seed, g, i), and a generation's trials are all built before any is evaluated, so a
// run is bit-identical for any thread count and when resumed from any generation's state.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "flapir/opt/batch_evaluator.hpp"
#include "flapir/opt/evaluator.hpp"
#include "flapir/opt/problem.hpp"
#include "flapir/opt/random.hpp"

namespace flapir::opt {

// Which optimiser. The success-history algorithms [5, 6] use current-to-pbest/1 mutation with
// an external archive of replaced parents, binomial crossover, F and CR drawn around memories
// of the values that succeeded, and a population that shrinks from its initial size to 4 over
// the evaluation budget (see population_after); they are single-objective.
enum class Algorithm {
  kLshadeNlpsr,  // L-SHADE [5] with the non-linear population size reduction of NL-SHADE-RSP
                 // [9] (the default: behind the better of pagmo's sade and de1220 on 2 of the
                 // 48 cases of results/de_comparison/, L-SHADE as published on 4)
  kLshade,       // L-SHADE [5] as published (ahead of jSO on separable multimodal problems at
                 // short budgets, measured in results/de_comparison/)
  kJso,          // jSO [6]: L-SHADE with a weighted mutation and schedules of p, F and CR
  kClassic,      // DE [1] with `strategy` and `crossover`, jDE [2] when self_adaptive; GDE3 [4]
                 // for several objectives
  kDemo,         // several objectives only (their default): the classic DE's variation and
                 // GDE3's trial-against-parent rule, as in DEMO [7], with the front that does not
                 // fit cut by hypervolume contribution as in SMS-EMOA [8] instead of by crowding,
                 // and trials outside the bounds projected onto them (ahead of NSGA-II on ZDT1-4,
                 // ZDT6 and DTLZ2, measured in results/de_comparison/)
};

// True for the single-objective success-history algorithms (jSO, both L-SHADEs), whose
// population shrinks over the evaluation budget.
constexpr bool is_success_history(Algorithm a) {
  return a == Algorithm::kLshadeNlpsr || a == Algorithm::kLshade || a == Algorithm::kJso;
}

// The optimiser's name in reports and tables: "L-SHADE-NLPSR", "L-SHADE", "jSO", "classic DE"
// or "DEMO".
const char* algorithm_title(Algorithm a);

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
  Algorithm algorithm = Algorithm::kLshadeNlpsr;
  // Classic DE and DEMO only:
  Strategy strategy = Strategy::kRand1;
  Crossover crossover = Crossover::kBinomial;
  double f = 0.5;            // differential weight (initial value when self-adaptive)
  double cr = 0.9;           // crossover rate (initial value when self-adaptive)
  bool self_adaptive = true; // jDE [2]: tau1 = tau2 = 0.1, F in [0.1, 1], CR in [0, 1]
  // All algorithms:
  int population = 0;             // initial size; 0: jSO 25 ln(D) sqrt(D), L-SHADE 18 D [5, 6]
                                  // (with max_evaluations: at most max_evaluations / 300, with the
                                  // non-linear reduction / 223), classic 10 D; at least 8
  int max_generations = 100;      // 0: no limit (another stopping rule is then required).
                                  // jSO, L-SHADE: no generation limit; without max_evaluations
                                  // it sets the budget, population x (max_generations + 1)
  long long max_evaluations = 0;  // 0: no budget; else stop before exceeding it
  double tolerance = 0.0;    // single objective: stop when the feasible population's spread of
                             // the objective is <= tolerance (0: never)
  std::uint64_t seed = 1;
  int archive_capacity = 0;  // several objectives: non-dominated archive size (0: 2 x population),
                             // cut as the population is (DEMO: by hypervolume; GDE3: crowding)

  // Empty when valid, else a message that starts with the field at fault (e.g. "population").
  std::string validate() const;
};

// One member of the population.
struct Individual {
  std::vector<double> x;
  Evaluation evaluation;
  double f = 0.5, cr = 0.9;  // the F and CR it was made with (jDE: that it carries on)
};

// Marks a memory of CR that has become terminal (CR = 0 from then on) in jSO and L-SHADE [5].
inline constexpr double kTerminalCr = -1.0;

// The whole state of a run after a generation: enough to continue it exactly.
struct DeState {
  int generation = 0;             // generations completed (0 = initial population)
  long long evaluations = 0;
  std::vector<Individual> population;
  // Several objectives: the non-dominated feasible designs. jSO, L-SHADE: the parents
  // replaced by better trials (the external archive of [5]).
  std::vector<Individual> archive;
  // jSO, L-SHADE: the memories of F and CR (each of success_history_size() slots; a CR
  // memory may be kTerminalCr) and the slot updated next. Empty for classic DE.
  std::vector<double> memory_f, memory_cr;
  int memory_slot = 0;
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
  DeState initialise(const Evaluator& evaluator, GenerationRecord* record = nullptr) const;
  // One generation: trials from the state, evaluated as a batch, then selection. Sets
  // stop_reason when a stopping rule is met afterwards.
  void step(DeState& state, const Evaluator& evaluator,
            GenerationRecord* record = nullptr) const;
  // Runs generations until a stopping rule holds.
  DeState run(const Evaluator& evaluator) const;

  // Index of the best member by the feasibility rules (single objective), or of a member of
  // the first front (several objectives).
  std::size_t best_index(const DeState& state) const;
  // Why the run should stop now (empty: go on).
  std::string stop_reason(const DeState& state) const;
  const DeSettings& settings() const { return s_; }
  // The initial population size.
  int population_size() const { return population_; }
  // The initial population size `settings` give for `dimension` variables.
  static int initial_population(const DeSettings& settings, std::size_t dimension);
  // jSO, L-SHADE: true (the population shrinks; the size after generation g depends on the
  // evaluations spent). Classic DE: false.
  bool shrinks() const { return is_success_history(s_.algorithm); }
  // The population size jSO or L-SHADE keeps after `evaluations` (t = evaluations / budget()),
  // from population_size() = N0 down to kMinPopulation = N1 at the budget, rounded (never
  // below N1): linearly, N0 + (N1 - N0) t [5, eq. 7], or with the non-linear reduction
  // N0 + (N1 - N0) t^(1 - t) [9], which shrinks faster early (half-way at t = 0.35).
  int population_after(long long evaluations) const;
  // The evaluation budget: max_evaluations, or for jSO and L-SHADE without it the one
  // max_generations sets (0: none).
  long long budget() const { return budget_; }
  // Number of memory slots of F and CR (0 for classic DE).
  int success_history_size() const;
  // Empty when `state` can have been produced by this optimiser (sizes of its memories,
  // population and archive within their limits), else what is wrong, e.g. for a checkpoint.
  std::string check_state(const DeState& state) const;

  static constexpr int kMinPopulation = 4;  // final population of jSO and L-SHADE [5, 6]
  // jSO, L-SHADE: the automatic initial population is at most max_evaluations / this
  // (measured: results/de_comparison/). With the non-linear reduction: at most
  // max_evaluations / kEvaluationsPerMemberNonlinear, the same mean population over the
  // budget: the mean of 1 - t^(1 - t) over t in [0, 1] is 0.3715 against the line's 0.5,
  // and 300 x 0.3715 / 0.5 = 223.
  static constexpr double kEvaluationsPerMember = 300.0;
  static constexpr double kEvaluationsPerMemberNonlinear = 223.0;

 private:
  void step_classic(DeState& state, const Evaluator& evaluator, GenerationRecord* record) const;
  void step_success_history(DeState& state, const Evaluator& evaluator,
                            GenerationRecord* record) const;
  void init_success_history(DeState& state) const;
  std::vector<double> trial(const DeState& state, std::size_t i, std::size_t best, double f,
                            double cr, Random& rng) const;
  void round_integers(std::vector<double>& x) const;
  // Puts each component of trial `u` outside the bounds on the violated bound (DEMO: the
  // projection NSGA-II's operators use, so that a front on a bound is reached exactly, not
  // approached geometrically) or halfway between the parent's value and the bound (the
  // others, as published), then rounds the integer variables.
  void repair(std::vector<double>& u, const std::vector<double>& parent) const;
  void update_archive(DeState& state, const std::vector<Individual>& candidates) const;
  // The `keep` best of `points` by rank, the last front cut as the algorithm does.
  std::vector<std::size_t> select_by_rank(const std::vector<Evaluation>& points, std::size_t keep) const;

  const Problem& problem_;
  DeSettings s_;
  std::vector<double> lo_, hi_;
  std::vector<bool> integer_;
  bool any_integer_ = false;  // some variable is an integer
  int population_;
  long long budget_ = 0;
};

// a is better than b by the feasibility rules [3]: feasible beats infeasible, smaller
// violation between infeasible ones, smaller first objective between feasible ones.
bool better(const Evaluation& a, const Evaluation& b);

// What the feasibility rules read of an evaluation, computed once (for ranking many members):
// its violation, and its first objective when it is feasible (0 otherwise).
struct Standing {
  double violation = 0.0, objective = 0.0;
};
Standing standing(const Evaluation& e);
// better() on standings: better(a, b) == better(standing(a), standing(b)).
bool better(const Standing& a, const Standing& b);

}  // namespace flapir::opt
