// Differential Evolution: settings, the classic DE with jDE, GDE3 and DEMO, feasibility rules and
// the stopping rules (see differential_evolution.hpp; jSO and L-SHADE: success_history.cpp).
#include "flapir/opt/differential_evolution.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "flapir/opt/pareto.hpp"
#include "flapir/opt/random.hpp"

namespace flapir::opt {

namespace {
constexpr double kTau = 0.1;              // jDE adaptation probabilities [2]
constexpr double kFLower = 0.1, kFRange = 0.9;

// Picks `count` distinct indices in [0, n) other than `exclude`.
void pick_distinct(Random& rng, std::size_t n, std::size_t exclude, std::size_t count,
                   std::size_t* out) {
  for (std::size_t k = 0; k < count; ++k) {
    for (;;) {
      const std::size_t r = rng.below(n);
      bool used = r == exclude;
      for (std::size_t j = 0; j < k && !used; ++j) used = out[j] == r;
      if (!used) {
        out[k] = r;
        break;
      }
    }
  }
}
}  // namespace

Standing standing(const Evaluation& e) {
  const double v = e.violation();
  return {v, v == 0.0 ? e.objectives[0] : 0.0};
}

bool better(const Standing& a, const Standing& b) {
  if (a.violation == 0.0 && b.violation == 0.0) return a.objective < b.objective;
  if (a.violation == 0.0 || b.violation == 0.0) return a.violation == 0.0;
  return a.violation < b.violation;
}

bool better(const Evaluation& a, const Evaluation& b) { return better(standing(a), standing(b)); }

std::string DeSettings::validate() const {
  if (population != 0 && population < 6) return "population must be 0 (automatic) or >= 6";
  if (is_success_history(algorithm) && max_generations == 0 && max_evaluations == 0)
    return "max_evaluations or max_generations must be set for jSO and L-SHADE (their "
           "population shrinks over the evaluation budget)";
  if (population > kMaxPopulation)
    return "population must be at most " + std::to_string(kMaxPopulation) + " (memory)";
  if (!(f > 0.0 && f <= 2.0)) return "F must be in (0, 2]";
  if (!(cr >= 0.0 && cr <= 1.0)) return "CR must be in [0, 1]";
  if (max_generations < 0) return "max_generations must be >= 0";
  if (max_evaluations < 0) return "max_evaluations must be >= 0";
  if (max_generations == 0 && max_evaluations == 0 && !(tolerance > 0.0))
    return "max_generations, max_evaluations and tolerance are all 0: no stopping rule (set a "
           "generation limit, an evaluation budget or a tolerance)";
  if (!(tolerance >= 0.0 && std::isfinite(tolerance))) return "tolerance must be a finite number >= 0";
  if (archive_capacity < 0) return "archive_capacity must be >= 0";
  if (archive_capacity > kMaxPopulation)
    return "archive_capacity must be at most " + std::to_string(kMaxPopulation) + " (memory)";
  return "";
}

DifferentialEvolution::DifferentialEvolution(const Problem& problem, DeSettings settings)
    : problem_(problem),
      s_(settings),
      lo_(problem.lower_bounds()),
      hi_(problem.upper_bounds()),
      integer_(problem.integer_variables()),
      any_integer_(std::find(integer_.begin(), integer_.end(), true) != integer_.end()) {
  const std::string error = s_.validate();
  if (!error.empty()) throw std::invalid_argument(error);
  const std::size_t d = problem.dimension();
  if (d == 0 || lo_.size() != d || hi_.size() != d || integer_.size() != d)
    throw std::invalid_argument(problem.name() + ": bounds do not match the dimension");
  for (std::size_t j = 0; j < d; ++j) {
    if (!(lo_[j] < hi_[j]) || !std::isfinite(lo_[j]) || !std::isfinite(hi_[j]))
      throw std::invalid_argument(problem.name() + ": bounds of variable " + std::to_string(j) +
                                  " must be finite with lower < upper");
  }
  if (shrinks() && problem.objectives() > 1)
    throw std::invalid_argument(
        "jSO and L-SHADE are single-objective; use DEMO or the classic DE (GDE3) for several objectives");
  if (s_.algorithm == Algorithm::kDemo && problem.objectives() < 2)
    throw std::invalid_argument("DEMO is for several objectives; use L-SHADE, jSO or the classic DE for one");
  population_ = initial_population(s_, d);
  budget_ = s_.max_evaluations > 0 ? s_.max_evaluations
            : shrinks()            ? static_cast<long long>(population_) * (s_.max_generations + 1)
                                   : 0;
  if (s_.max_evaluations > 0 && s_.max_evaluations < population_)
    throw std::invalid_argument("max_evaluations must be at least the population (" +
                                std::to_string(population_) + ")");
}

const char* algorithm_title(Algorithm a) {
  switch (a) {
    case Algorithm::kLshadeNlpsr:
      return "L-SHADE-NLPSR";
    case Algorithm::kLshade:
      return "L-SHADE";
    case Algorithm::kJso:
      return "jSO";
    case Algorithm::kClassic:
      return "classic DE";
    case Algorithm::kDemo:
      return "DEMO";
  }
  return "?";
}

int DifferentialEvolution::initial_population(const DeSettings& settings, std::size_t dimension) {
  if (settings.population > 0) return settings.population;
  const double n = static_cast<double>(dimension);
  const Algorithm a = settings.algorithm;
  double automatic = a == Algorithm::kJso    ? 25.0 * std::log(n) * std::sqrt(n)
                     : is_success_history(a) ? 18.0 * n
                                             : 10.0 * n;
  // The published sizes are for budgets of 10,000 evaluations per variable; on shorter ones
  // they leave too few generations (measured: results/de_comparison/).
  if (is_success_history(a) && settings.max_evaluations > 0) {
    const double per_member =
        a == Algorithm::kLshadeNlpsr ? kEvaluationsPerMemberNonlinear : kEvaluationsPerMember;
    automatic = std::min(automatic, static_cast<double>(settings.max_evaluations) / per_member);
  }
  return std::clamp(static_cast<int>(std::lround(automatic)), 8, kMaxPopulation);
}

void DifferentialEvolution::round_integers(std::vector<double>& x) const {
  if (!any_integer_) return;
  for (std::size_t j = 0; j < x.size(); ++j)
    if (integer_[j]) x[j] = std::clamp(std::round(x[j]), std::ceil(lo_[j]), std::floor(hi_[j]));
}

DeState DifferentialEvolution::initialise(const Evaluator& evaluator,
                                          GenerationRecord* record) const {
  DeState state;
  std::vector<std::vector<double>> xs(population_);
  for (int i = 0; i < population_; ++i) {
    Random rng(s_.seed, 0, static_cast<std::uint64_t>(i));
    xs[i].resize(lo_.size());
    for (std::size_t j = 0; j < lo_.size(); ++j) xs[i][j] = rng.uniform(lo_[j], hi_[j]);
    round_integers(xs[i]);
  }
  std::vector<double> seconds;
  // (Each evaluation is timed only for the record: timing costs more than a cheap objective.)
  std::vector<Evaluation> evals = evaluator.evaluate(xs, record ? &seconds : nullptr);
  for (int i = 0; i < population_; ++i) state.population.push_back({xs[i], evals[i], s_.f, s_.cr});
  state.evaluations = population_;
  if (problem_.objectives() > 1) update_archive(state, state.population);
  if (shrinks()) init_success_history(state);
  if (record) *record = {std::move(xs), std::move(evals), std::move(seconds)};
  state.stop_reason = stop_reason(state);
  return state;
}

std::vector<double> DifferentialEvolution::trial(const DeState& state, std::size_t i,
                                                 std::size_t best, double f, double cr,
                                                 Random& rng) const {
  const auto& pop = state.population;
  const std::size_t n = pop.size(), d = lo_.size();
  std::size_t r[5];
  const std::size_t needed = s_.strategy == Strategy::kRand2 ? 5
                             : s_.strategy == Strategy::kRand1 ? 3 : 2;
  pick_distinct(rng, n, i, needed, r);
  const std::vector<double>& xi = pop[i].x;
  const auto mutant = [&](std::size_t j) {  // component j of the mutant vector
    switch (s_.strategy) {
      case Strategy::kRand1:
        return pop[r[0]].x[j] + f * (pop[r[1]].x[j] - pop[r[2]].x[j]);
      case Strategy::kBest1:
        return pop[best].x[j] + f * (pop[r[0]].x[j] - pop[r[1]].x[j]);
      case Strategy::kCurrentToBest1:
        return xi[j] + f * (pop[best].x[j] - xi[j]) + f * (pop[r[0]].x[j] - pop[r[1]].x[j]);
      case Strategy::kRand2:
        break;
    }
    return pop[r[0]].x[j] + f * (pop[r[1]].x[j] - pop[r[2]].x[j]) + f * (pop[r[3]].x[j] - pop[r[4]].x[j]);
  };
  // Crossover with the parent: at least one component from the mutant.
  std::vector<double> u = xi;
  if (s_.crossover == Crossover::kBinomial) {
    const std::size_t jrand = rng.below(d);
    for (std::size_t j = 0; j < d; ++j)
      if (j == jrand || rng.uniform() < cr) u[j] = mutant(j);
  } else {
    std::size_t j = rng.below(d), length = 0;
    do {
      u[j] = mutant(j);
      j = (j + 1) % d;
      ++length;
    } while (length < d && rng.uniform() < cr);
  }
  repair(u, xi);
  return u;
}

void DifferentialEvolution::repair(std::vector<double>& u, const std::vector<double>& parent) const {
  const bool project = s_.algorithm == Algorithm::kDemo;
  for (std::size_t j = 0; j < u.size(); ++j) {
    if (u[j] < lo_[j]) u[j] = project ? lo_[j] : 0.5 * (lo_[j] + parent[j]);
    if (u[j] > hi_[j]) u[j] = project ? hi_[j] : 0.5 * (hi_[j] + parent[j]);
  }
  round_integers(u);
}

std::size_t DifferentialEvolution::best_index(const DeState& state) const {
  const auto& pop = state.population;
  if (problem_.objectives() > 1) {
    std::vector<Evaluation> evals;
    for (const Individual& ind : pop) evals.push_back(ind.evaluation);
    return non_dominated_fronts(evals).front().front();
  }
  std::size_t best = 0;
  for (std::size_t i = 1; i < pop.size(); ++i)
    if (better(pop[i].evaluation, pop[best].evaluation)) best = i;
  return best;
}

void DifferentialEvolution::step(DeState& state, const Evaluator& evaluator,
                                 GenerationRecord* record) const {
  if (shrinks()) step_success_history(state, evaluator, record);
  else step_classic(state, evaluator, record);
  state.stop_reason = stop_reason(state);
}

void DifferentialEvolution::step_classic(DeState& state, const Evaluator& evaluator,
                                         GenerationRecord* record) const {
  const int g = state.generation + 1;
  const std::size_t n = state.population.size();
  const bool multi = problem_.objectives() > 1;
  // Several objectives: "best" is a member of the first front chosen per individual.
  std::vector<std::size_t> first_front;
  std::size_t best = 0;
  if (multi) {
    std::vector<Evaluation> evals;
    for (const Individual& ind : state.population) evals.push_back(ind.evaluation);
    first_front = non_dominated_fronts(evals).front();
  } else {
    best = best_index(state);
  }
  std::vector<std::vector<double>> xs(n);
  std::vector<double> fs(n), crs(n);
  for (std::size_t i = 0; i < n; ++i) {
    Random rng(s_.seed, static_cast<std::uint64_t>(g), i);
    double f = state.population[i].f, cr = state.population[i].cr;
    if (s_.self_adaptive) {  // jDE [2]
      const double r1 = rng.uniform(), r2 = rng.uniform(), r3 = rng.uniform(), r4 = rng.uniform();
      if (r2 < kTau) f = kFLower + r1 * kFRange;
      if (r4 < kTau) cr = r3;
    }
    const std::size_t b = multi ? first_front[rng.below(first_front.size())] : best;
    xs[i] = trial(state, i, b, f, cr, rng);
    fs[i] = f;
    crs[i] = cr;
  }
  std::vector<double> seconds;
  // (Each evaluation is timed only for the record: timing costs more than a cheap objective.)
  std::vector<Evaluation> evals = evaluator.evaluate(xs, record ? &seconds : nullptr);
  state.evaluations += static_cast<long long>(n);

  if (!multi) {
    for (std::size_t i = 0; i < n; ++i)  // ties go to the trial (lets DE cross plateaus)
      if (!better(state.population[i].evaluation, evals[i])) {
        if (record) state.population[i] = {xs[i], evals[i], fs[i], crs[i]};
        else state.population[i] = {std::move(xs[i]), std::move(evals[i]), fs[i], crs[i]};
      }
  } else {
    std::vector<Individual> trials(n);
    for (std::size_t i = 0; i < n; ++i) trials[i] = {xs[i], evals[i], fs[i], crs[i]};
    // GDE3 [4], DEMO [7]: the trial replaces a parent it does not lose to; if neither
    // dominates the other both survive, and the grown population is cut back by rank, then by
    // crowding (GDE3) or hypervolume contribution (DEMO [8]).
    std::vector<Individual> next;
    for (std::size_t i = 0; i < n; ++i) {
      const Evaluation& p = state.population[i].evaluation;
      const Evaluation& t = trials[i].evaluation;
      if (dominates(p, t)) {
        next.push_back(state.population[i]);
      } else if (dominates(t, p) || t.objectives == p.objectives) {
        next.push_back(trials[i]);
      } else {
        next.push_back(state.population[i]);
        next.push_back(trials[i]);
      }
    }
    if (next.size() > n) {
      std::vector<Evaluation> ne;
      for (const Individual& ind : next) ne.push_back(ind.evaluation);
      std::vector<std::size_t> keep = select_by_rank(ne, n);
      std::sort(keep.begin(), keep.end());
      std::vector<Individual> cut;
      for (std::size_t k : keep) cut.push_back(next[k]);
      next = std::move(cut);
    }
    state.population = std::move(next);
    update_archive(state, trials);
  }
  state.generation = g;
  if (record) *record = {std::move(xs), std::move(evals), std::move(seconds)};
}

std::vector<std::size_t> DifferentialEvolution::select_by_rank(const std::vector<Evaluation>& points,
                                                               std::size_t keep) const {
  return s_.algorithm == Algorithm::kDemo ? select_by_rank_and_hypervolume(points, keep)
                                          : select_by_rank_and_crowding(points, keep);
}

void DifferentialEvolution::update_archive(DeState& state,
                                           const std::vector<Individual>& candidates) const {
  std::vector<Individual> pool = state.archive;
  for (const Individual& c : candidates)
    if (c.evaluation.feasible()) pool.push_back(c);
  std::vector<Evaluation> evals;
  for (const Individual& ind : pool) evals.push_back(ind.evaluation);
  if (pool.empty()) return;
  std::vector<std::size_t> front = non_dominated_fronts(evals).front();
  // Drop duplicates in objective space (a design re-found).
  std::vector<std::size_t> unique;
  for (std::size_t k : front) {
    bool seen = false;
    for (std::size_t u : unique) seen = seen || evals[u].objectives == evals[k].objectives;
    if (!seen) unique.push_back(k);
  }
  const std::size_t capacity = s_.archive_capacity > 0 ? static_cast<std::size_t>(s_.archive_capacity)
                                                       : 2 * static_cast<std::size_t>(population_);
  if (unique.size() > capacity)  // one front already: thinned, not sorted again
    unique = s_.algorithm == Algorithm::kDemo ? thin_by_hypervolume(evals, unique, capacity)
                                              : thin_by_crowding(evals, unique, capacity);
  std::vector<Individual> archive;
  for (std::size_t k : unique) archive.push_back(pool[k]);
  state.archive = std::move(archive);
}

std::string DifferentialEvolution::stop_reason(const DeState& state) const {
  // jSO and L-SHADE stop by their budget alone (max_generations sets it when max_evaluations
  // is 0).
  if (!shrinks() && s_.max_generations > 0 && state.generation >= s_.max_generations)
    return "generations";
  if (budget_ > 0 && state.evaluations + static_cast<long long>(state.population.size()) > budget_)
    return "budget";
  if (s_.tolerance > 0.0 && problem_.objectives() == 1) {
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (const Individual& ind : state.population) {
      if (!ind.evaluation.feasible()) return "";
      lo = std::min(lo, ind.evaluation.objectives[0]);
      hi = std::max(hi, ind.evaluation.objectives[0]);
    }
    if (hi - lo <= s_.tolerance) return "tolerance";
  }
  return "";
}

DeState DifferentialEvolution::run(const Evaluator& evaluator) const {
  DeState state = initialise(evaluator);
  while (state.stop_reason.empty()) step(state, evaluator);
  return state;
}

}  // namespace flapir::opt
