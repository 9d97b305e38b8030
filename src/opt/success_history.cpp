// jSO and L-SHADE: success-history adaptation of F and CR, current-to-pbest/1 mutation with
// an external archive, linear or non-linear population size reduction (see
// differential_evolution.hpp).
//
// One generation g of N members, with nfe evaluations spent of the budget B (progress
// t = nfe / B), following L-SHADE [5, Algorithm 1] and jSO [6, Algorithm 1]:
//  - member i draws a memory slot r; CR_i ~ Normal(M_CR[r], 0.1) clipped to [0, 1] (0 when
//    M_CR[r] is terminal), F_i ~ Cauchy(M_F[r], 0.1) redrawn while <= 0 and cut at 1.
//    jSO [6, eqs. 4-5]: CR_i >= 0.7 while t < 0.25 and >= 0.6 while t < 0.5; F_i <= 0.7 while
//    t < 0.6.
//  - v = x_i + Fw (x_pbest - x_i) + F_i (x_r1 - x_r2) [5, eq. 3], x_pbest one of the best
//    max(2, round(p N)) members, x_r1 from the population, x_r2 from the population and the
//    archive, all distinct from i and from each other. L-SHADE: Fw = F_i, p = 0.11. jSO [6,
//    eq. 6]: Fw = 0.7 F_i while t < 0.2, 0.8 F_i while t < 0.4, else 1.2 F_i; p falls
//    linearly from 0.25 to 0.125 over the budget.
//  - binomial crossover; a component outside the bounds goes halfway to the bound [5].
//  - selection by the feasibility rules, ties to the trial. A trial strictly better than its
//    parent sends the parent to the archive and records (F_i, CR_i) with a weight: the
//    objective's improvement when both are feasible, else the decrease of the violation (all
//    successes weigh alike when one of these is not finite, e.g. a failed parent).
//  - memory slot k takes the weighted Lehmer means of the successful F and CR [5, eqs. 8-10]
//    (jSO: the mean of that and its old value); a CR memory becomes terminal when every
//    successful CR was 0 and stays so. k cycles over the H slots (jSO: over H - 1, the last
//    slot holding F = CR = 0.9).
//  - the population shrinks to population_after(nfe + N) by dropping its worst members [5,
//    eq. 7] (L-SHADE-NLPSR: on NL-SHADE-RSP's curve [9]), and the archive to round(r_arc N)
//    by dropping random members. L-SHADE-NLPSR is L-SHADE in every other respect.
// Randomness: member i of generation g draws from Random(seed, g, i), the archive's cut from
// Random(seed, g, kArchiveStream): bit-identical for any thread count and across a resume.
#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>
#include <tuple>

#include "flapir/opt/differential_evolution.hpp"

namespace flapir::opt {

namespace {

// The published settings of each algorithm.
struct SuccessHistoryParameters {
  int memory_size;         // H
  double archive_rate;     // r_arc: archive size / population size
  double p_start, p_end;   // pbest fraction at the start and at the end of the budget
  double initial_f, initial_cr;
  bool jso;                // jSO's schedules, weighted mutation and memory update
};
constexpr SuccessHistoryParameters kLshade{6, 2.6, 0.11, 0.11, 0.5, 0.5, false};  // [5], CEC 2014
constexpr SuccessHistoryParameters kJso{5, 1.0, 0.25, 0.125, 0.3, 0.8, true};     // [6]
constexpr double kJsoFixedMemory = 0.9;  // jSO's last memory slot, F and CR [6]
constexpr double kSpread = 0.1;          // scale of the Normal and Cauchy draws [5]
constexpr std::uint64_t kArchiveStream = 0xFFFFFFFFULL;  // above any member index

const SuccessHistoryParameters& parameters(Algorithm a) {
  return a == Algorithm::kJso ? kJso : kLshade;
}

// The archive's size limit for a population of n, round(r_arc n) [5].
std::size_t archive_capacity(const SuccessHistoryParameters& p, std::size_t n) {
  return static_cast<std::size_t>(std::round(p.archive_rate * static_cast<double>(n)));
}

// Weighted Lehmer mean sum w s^2 / sum w s [5, eq. 9]; 0 when sum w s is 0.
double lehmer_mean(const std::vector<double>& s, const std::vector<double>& w) {
  double num = 0.0, den = 0.0;
  for (std::size_t k = 0; k < s.size(); ++k) {
    num += w[k] * s[k] * s[k];
    den += w[k] * s[k];
  }
  return den > 0.0 ? num / den : 0.0;
}

// Populations up to this size are ranked by insertion, larger ones by std::sort.
constexpr std::size_t kInsertionRanking = 128;

// The indices of `standings` from the best by the feasibility rules, ties by index (the order
// a stable sort by better() gives): std::sort of (violation, objective, index), which gives
// that order since better() is the lexicographic order of (violation, objective) (a
// standing's objective is 0 when it is infeasible, and no violation is NaN: a failed or
// non-finite evaluation's is infinite). Up to kInsertionRanking members a stable insertion
// sort instead: on the 10-D sphere run at 50 members std::sort took 296-298 ns per
// evaluation against its 285-286 (std::stable_sort, which allocates a buffer on every call,
// 5 % more); beyond, its O(n^2) took a third of L-SHADE's own time at 1024 members.
std::vector<std::size_t> ranked(const std::vector<Standing>& standings) {
  std::vector<std::size_t> order(standings.size());
  if (order.size() <= kInsertionRanking) {
    for (std::size_t i = 0; i < order.size(); ++i) {
      std::size_t k = i;
      for (; k > 0 && better(standings[i], standings[order[k - 1]]); --k) order[k] = order[k - 1];
      order[k] = i;
    }
    return order;
  }
  struct Key {
    double violation, objective;
    std::size_t index;
  };
  std::vector<Key> keys(standings.size());
  for (std::size_t i = 0; i < keys.size(); ++i)
    keys[i] = {standings[i].violation, standings[i].objective, i};
  std::sort(keys.begin(), keys.end(), [](const Key& x, const Key& y) {
    return std::tie(x.violation, x.objective, x.index) <
           std::tie(y.violation, y.objective, y.index);
  });
  for (std::size_t r = 0; r < keys.size(); ++r) order[r] = keys[r].index;
  return order;
}

// How much better `trial` is than `parent` (given that it is better): see the file comment.
double improvement(const Standing& parent, const Standing& trial) {
  if (parent.violation == 0.0 && trial.violation == 0.0) return parent.objective - trial.objective;
  return parent.violation - trial.violation;
}

}  // namespace

int DifferentialEvolution::success_history_size() const {
  return shrinks() ? parameters(s_.algorithm).memory_size : 0;
}

int DifferentialEvolution::population_after(long long evaluations) const {
  if (!shrinks()) return population_;
  const double t = std::min(1.0, static_cast<double>(evaluations) / static_cast<double>(budget_));
  // [5, eq. 7], or NL-SHADE-RSP's [9]
  const double shape = s_.algorithm == Algorithm::kLshadeNlpsr ? std::pow(t, 1.0 - t) : t;
  const double n = static_cast<double>(population_) +
                   (static_cast<double>(kMinPopulation) - static_cast<double>(population_)) * shape;
  return std::max(kMinPopulation, static_cast<int>(std::lround(n)));
}

void DifferentialEvolution::init_success_history(DeState& state) const {
  const SuccessHistoryParameters& p = parameters(s_.algorithm);
  state.memory_f.assign(static_cast<std::size_t>(p.memory_size), p.initial_f);
  state.memory_cr.assign(static_cast<std::size_t>(p.memory_size), p.initial_cr);
  if (p.jso) state.memory_f.back() = state.memory_cr.back() = kJsoFixedMemory;
  state.memory_slot = 0;
  for (Individual& ind : state.population) {
    ind.f = p.initial_f;
    ind.cr = p.initial_cr;
  }
}

std::string DifferentialEvolution::check_state(const DeState& state) const {
  const std::size_t h = static_cast<std::size_t>(success_history_size());
  const std::size_t n = state.population.size();
  if (!shrinks()) {
    if (n != static_cast<std::size_t>(population_))
      return "population: " + std::to_string(n) + " members, not the run's " + std::to_string(population_);
    if (!state.memory_f.empty() || !state.memory_cr.empty())
      return "memory: success-history memories in a classic DE run";
    return "";
  }
  // The population never grows, and a budget only grows (resume), so after a generation it is
  // at most the size of the linear reduction at the evaluations spent (the initial population
  // is not reduced).
  const int most = state.generation == 0 ? population_ : population_after(state.evaluations);
  if (n < static_cast<std::size_t>(kMinPopulation) || n > static_cast<std::size_t>(most))
    return "population: " + std::to_string(n) + " members, not between " +
           std::to_string(kMinPopulation) + " and the " + std::to_string(most) + " of the run after " +
           std::to_string(state.evaluations) + " evaluations";
  const std::size_t capacity = archive_capacity(parameters(s_.algorithm), n);
  if (state.archive.size() > capacity)
    return "archive: " + std::to_string(state.archive.size()) + " members, more than " +
           std::to_string(capacity) + " for a population of " + std::to_string(n);
  if (state.memory_f.size() != h || state.memory_cr.size() != h)
    return "memory: " + std::to_string(state.memory_f.size()) + " slots, not " + std::to_string(h);
  for (std::size_t k = 0; k < h; ++k) {
    if (!(state.memory_f[k] > 0.0 && state.memory_f[k] <= 1.0))
      return "memory: F memory outside (0, 1]";
    if (!((state.memory_cr[k] >= 0.0 && state.memory_cr[k] <= 1.0) || state.memory_cr[k] == kTerminalCr))
      return "memory: CR memory outside [0, 1]";
  }
  if (state.memory_slot < 0 || state.memory_slot >= static_cast<int>(h))
    return "memory: slot " + std::to_string(state.memory_slot) + " outside 0.." + std::to_string(h - 1);
  return "";
}

void DifferentialEvolution::step_success_history(DeState& state, const Evaluator& evaluator,
                                                 GenerationRecord* record) const {
  const SuccessHistoryParameters& p = parameters(s_.algorithm);
  const int g = state.generation + 1;
  const std::size_t n = state.population.size(), d = lo_.size();
  const std::size_t archived = state.archive.size();
  const double t = std::min(1.0, static_cast<double>(state.evaluations) / static_cast<double>(budget_));
  const auto& pop = state.population;

  // Members ranked by the feasibility rules (ties by index), for pbest.
  std::vector<Standing> standings(n);
  for (std::size_t i = 0; i < n; ++i) standings[i] = standing(pop[i].evaluation);
  const std::vector<std::size_t> rank = ranked(standings);
  const double fraction = p.p_start + (p.p_end - p.p_start) * t;
  const std::size_t top =
      std::clamp<std::size_t>(static_cast<std::size_t>(std::lround(fraction * static_cast<double>(n))), 2, n);

  std::vector<std::vector<double>> xs(n);
  std::vector<double> fs(n), crs(n);
  for (std::size_t i = 0; i < n; ++i) {
    Random rng(s_.seed, static_cast<std::uint64_t>(g), i);
    const std::size_t slot = rng.below(state.memory_f.size());
    const double mcr = state.memory_cr[slot];
    double cr = mcr == kTerminalCr ? 0.0 : std::clamp(mcr + kSpread * rng.normal(), 0.0, 1.0);
    double f = 0.0;
    for (int tries = 0; f <= 0.0; ++tries)  // Cauchy(M_F, 0.1), redrawn while <= 0
      f = tries < 1000 ? state.memory_f[slot] + kSpread * std::tan(std::numbers::pi * (rng.uniform() - 0.5))
                       : state.memory_f[slot];
    f = std::min(f, 1.0);
    double fw = f;
    if (p.jso) {
      if (t < 0.25) cr = std::max(cr, 0.7);
      else if (t < 0.5) cr = std::max(cr, 0.6);
      if (t < 0.6) f = std::min(f, 0.7);
      fw = (t < 0.2 ? 0.7 : t < 0.4 ? 0.8 : 1.2) * f;
    }
    const std::size_t best = rank[rng.below(top)];
    std::size_t r1 = i, r2 = i;
    while (r1 == i) r1 = rng.below(n);
    while (r2 == i || r2 == r1) r2 = rng.below(n + archived);
    const std::vector<double>& x2 = r2 < n ? pop[r2].x : state.archive[r2 - n].x;
    const std::vector<double>& xi = pop[i].x;
    std::vector<double> u = xi;
    const std::size_t jrand = rng.below(d);
    for (std::size_t j = 0; j < d; ++j)
      if (j == jrand || rng.uniform() < cr)
        u[j] = xi[j] + fw * (pop[best].x[j] - xi[j]) + f * (pop[r1].x[j] - x2[j]);
    repair(u, xi);
    xs[i] = std::move(u);
    fs[i] = f;
    crs[i] = cr;
  }
  std::vector<double> seconds;
  // (Each evaluation is timed only for the record: timing costs more than a cheap objective.)
  std::vector<Evaluation> evals = evaluator.evaluate(xs, record ? &seconds : nullptr);
  state.evaluations += static_cast<long long>(n);

  // Selection, with the successful parameters and their weights.
  std::vector<double> good_f, good_cr, weight;
  good_f.reserve(n);
  good_cr.reserve(n);
  weight.reserve(n);
  bool finite = true;
  for (std::size_t i = 0; i < n; ++i) {
    const Standing parent = standings[i], offspring = standing(evals[i]);
    if (better(parent, offspring)) continue;
    // The record keeps the trials: copies then, moves without one.
    Individual trial = record ? Individual{xs[i], evals[i], fs[i], crs[i]}
                              : Individual{std::move(xs[i]), std::move(evals[i]), fs[i], crs[i]};
    standings[i] = offspring;
    if (better(offspring, parent)) {
      good_f.push_back(fs[i]);
      good_cr.push_back(crs[i]);
      weight.push_back(improvement(parent, offspring));
      finite = finite && std::isfinite(weight.back()) && weight.back() > 0.0;
      state.archive.push_back(std::move(state.population[i]));
    }
    state.population[i] = std::move(trial);
  }
  if (!good_f.empty()) {
    if (!finite) std::fill(weight.begin(), weight.end(), 1.0);
    const std::size_t k = static_cast<std::size_t>(state.memory_slot);
    const double mean_f = lehmer_mean(good_f, weight), mean_cr = lehmer_mean(good_cr, weight);
    const bool terminal = state.memory_cr[k] == kTerminalCr ||
                          *std::max_element(good_cr.begin(), good_cr.end()) == 0.0;
    if (p.jso) {
      state.memory_f[k] = 0.5 * (mean_f + state.memory_f[k]);
      state.memory_cr[k] = terminal ? kTerminalCr : 0.5 * (mean_cr + state.memory_cr[k]);
    } else {
      state.memory_f[k] = mean_f;
      state.memory_cr[k] = terminal ? kTerminalCr : mean_cr;
    }
    const int cycle = p.jso ? p.memory_size - 1 : p.memory_size;
    state.memory_slot = (state.memory_slot + 1) % cycle;
  }

  // Linear population size reduction: the worst members go (the rest keep their order).
  const std::size_t keep = static_cast<std::size_t>(population_after(state.evaluations));
  if (keep < n) {
    const std::vector<std::size_t> order = ranked(standings);
    std::vector<bool> kept(n, false);
    for (std::size_t r = 0; r < keep; ++r) kept[order[r]] = true;
    std::vector<Individual> next;
    next.reserve(keep);
    for (std::size_t i = 0; i < n; ++i)
      if (kept[i]) next.push_back(std::move(state.population[i]));
    state.population = std::move(next);
  }
  const std::size_t capacity = archive_capacity(p, state.population.size());
  if (state.archive.size() > capacity) {
    // Random members go one at a time (each draw over those left), on their indices; the
    // members left then move up once, in order.
    Random cut(s_.seed, static_cast<std::uint64_t>(g), kArchiveStream);
    std::vector<std::size_t> left(state.archive.size());
    std::iota(left.begin(), left.end(), 0);
    while (left.size() > capacity) left.erase(left.begin() + static_cast<std::ptrdiff_t>(cut.below(left.size())));
    for (std::size_t w = 0; w < left.size(); ++w)
      if (left[w] != w) state.archive[w] = std::move(state.archive[left[w]]);
    state.archive.erase(state.archive.begin() + static_cast<std::ptrdiff_t>(left.size()), state.archive.end());
  }
  state.generation = g;
  if (record) *record = {std::move(xs), std::move(evals), std::move(seconds)};
}

}  // namespace flapir::opt
