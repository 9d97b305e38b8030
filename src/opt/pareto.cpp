// Constrained dominance, non-dominated sorting, crowding and hypervolume (see pareto.hpp).
#include "flapir/opt/pareto.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <numeric>
#include <queue>

namespace flapir::opt {

namespace {

// dominates() with the violations va, vb of a and b given.
bool dominates(const Evaluation& a, double va, const Evaluation& b, double vb) {
  if (va == 0.0 && vb > 0.0) return true;
  if (va > 0.0 || vb > 0.0) return va < vb;
  bool better = false;
  for (std::size_t k = 0; k < a.objectives.size(); ++k) {
    if (a.objectives[k] > b.objectives[k]) return false;
    if (a.objectives[k] < b.objectives[k]) better = true;
  }
  return better;
}

}  // namespace

bool dominates(const Evaluation& a, const Evaluation& b) {
  return dominates(a, a.violation(), b, b.violation());
}

std::vector<std::vector<std::size_t>> non_dominated_fronts(const std::vector<Evaluation>& p) {
  const std::size_t n = p.size();
  std::vector<std::vector<std::size_t>> dominated(n);
  std::vector<std::size_t> count(n, 0);
  std::vector<std::vector<std::size_t>> fronts(1);
  std::vector<double> v(n);
  for (std::size_t i = 0; i < n; ++i) v[i] = p[i].violation();
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 1; j < n; ++j) {
      if (dominates(p[i], v[i], p[j], v[j])) {
        dominated[i].push_back(j);
        ++count[j];
      } else if (dominates(p[j], v[j], p[i], v[i])) {
        dominated[j].push_back(i);
        ++count[i];
      }
    }
  }
  for (std::size_t i = 0; i < n; ++i)
    if (count[i] == 0) fronts[0].push_back(i);
  while (!fronts.back().empty()) {
    std::vector<std::size_t> next;
    for (std::size_t i : fronts.back())
      for (std::size_t j : dominated[i])
        if (--count[j] == 0) next.push_back(j);
    std::sort(next.begin(), next.end());
    fronts.push_back(std::move(next));
  }
  fronts.pop_back();
  return fronts;
}

std::vector<double> crowding_distances(const std::vector<Evaluation>& p,
                                       const std::vector<std::size_t>& front) {
  const std::size_t n = front.size();
  std::vector<double> d(n, 0.0);
  if (n == 0) return d;
  const std::size_t m = p[front[0]].objectives.size();
  std::vector<std::size_t> order(n);
  for (std::size_t k = 0; k < m; ++k) {
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
      return p[front[a]].objectives[k] < p[front[b]].objectives[k];
    });
    const double lo = p[front[order.front()]].objectives[k];
    const double hi = p[front[order.back()]].objectives[k];
    d[order.front()] = d[order.back()] = std::numeric_limits<double>::infinity();
    if (!(hi > lo)) continue;
    for (std::size_t r = 1; r + 1 < n; ++r) {
      d[order[r]] += (p[front[order[r + 1]]].objectives[k] - p[front[order[r - 1]]].objectives[k]) /
                     (hi - lo);
    }
  }
  return d;
}

namespace {

// Indices of the `keep` best points: whole fronts by rank, then the first front that does not
// fit cut down to the remaining places by `truncate(front, places)`.
template <typename Truncate>
std::vector<std::size_t> select_by_rank(const std::vector<Evaluation>& p, std::size_t keep,
                                        Truncate truncate) {
  std::vector<std::size_t> out;
  for (const std::vector<std::size_t>& front : non_dominated_fronts(p)) {
    if (out.size() + front.size() <= keep) {
      out.insert(out.end(), front.begin(), front.end());
      continue;
    }
    const std::vector<std::size_t> rest = truncate(front, keep - out.size());
    out.insert(out.end(), rest.begin(), rest.end());
    break;
  }
  return out;
}

}  // namespace

std::vector<std::size_t> thin_by_crowding(const std::vector<Evaluation>& p,
                                          std::vector<std::size_t> rest, std::size_t places) {
  while (rest.size() > places) {
    const std::vector<double> d = crowding_distances(p, rest);
    std::size_t worst = 0;
    for (std::size_t i = 1; i < rest.size(); ++i)
      if (d[i] < d[worst]) worst = i;
    rest.erase(rest.begin() + static_cast<std::ptrdiff_t>(worst));
  }
  return rest;
}

namespace {

bool all_finite(const std::vector<double>& v) {
  return std::all_of(v.begin(), v.end(), [](double x) { return std::isfinite(x); });
}

// Hypervolumes of subsets of a fixed set of 2- or 3-objective points, all strictly inside the
// reference box: sorted once, each subset's volume is a sweep with no allocation. Two
// objectives: x ascending, the area of the staircase. Three [2]: z ascending, keeping the 2-D
// staircase of the points swept (x ascending, y descending) and its area.
class SubsetVolume {
 public:
  SubsetVolume(const std::vector<std::vector<double>>& points, const std::vector<double>& reference)
      : m_(reference.size()), reference_(reference), order_(points.size()) {
    for (const std::vector<double>& p : points) points_.push_back({p[0], p[1], m_ == 3 ? p[2] : 0.0});
    std::iota(order_.begin(), order_.end(), 0);
    const std::size_t key = m_ - 1;  // sweep along the last objective
    std::stable_sort(order_.begin(), order_.end(), [&](std::size_t a, std::size_t b) {
      return points_[a][key] < points_[b][key] || (points_[a][key] == points_[b][key] && points_[a] < points_[b]);
    });
    staircase_.reserve(points.size());
  }

  // Volume dominated by the points with alive[i] set, except point `skip` (none if out of
  // range).
  double operator()(const std::vector<char>& alive, std::size_t skip) {
    return m_ == 2 ? area(alive, skip) : volume(alive, skip);
  }

 private:
  using Point = std::array<double, 3>;

  double area(const std::vector<char>& alive, std::size_t skip) const {
    // Swept by y ascending: each point adds (its x-extent left of the last one's x) x height.
    double total = 0.0, right = reference_[0];
    for (std::size_t i : order_) {
      if (!alive[i] || i == skip || !(points_[i][0] < right)) continue;
      total += (right - points_[i][0]) * (reference_[1] - points_[i][1]);
      right = points_[i][0];
    }
    return total;
  }

  double volume(const std::vector<char>& alive, std::size_t skip) {
    staircase_.clear();
    double area = 0.0, total = 0.0, z = 0.0;
    bool first = true;
    for (std::size_t i : order_) {
      if (!alive[i] || i == skip) continue;
      const auto [x, y, zi] = points_[i];
      if (!first) total += area * (zi - z);
      first = false;
      z = zi;
      auto it = std::lower_bound(staircase_.begin(), staircase_.end(), x,
                                 [](const std::pair<double, double>& s, double v) { return s.first < v; });
      const double left = it == staircase_.begin() ? reference_[1] : std::prev(it)->second;
      if (left <= y || (it != staircase_.end() && it->first == x && it->second <= y)) continue;  // covered
      // The area the point adds: above y under the staircase, from x to where the staircase
      // drops below y; the steps in between are dominated by it and go.
      double from = x, height = left;
      auto end = it;
      while (end != staircase_.end() && end->second >= y) {
        area += (end->first - from) * (height - y);
        from = end->first;
        height = end->second;
        ++end;
      }
      area += ((end == staircase_.end() ? reference_[0] : end->first) - from) * (height - y);
      it = staircase_.erase(it, end);
      staircase_.insert(it, {x, y});
    }
    return first ? 0.0 : total + area * (reference_[2] - z);
  }

  std::size_t m_;
  std::vector<double> reference_;
  std::vector<Point> points_;
  std::vector<std::size_t> order_;
  std::vector<std::pair<double, double>> staircase_;
};

}  // namespace

// A point's contribution (its exclusive volume) can only grow as others go, so contributions
// computed before the last drop are lower bounds: the least is recomputed and dropped only if it
// is still the least (exact greedy thinning, few recomputations per drop).
std::vector<std::size_t> thin_by_hypervolume(const std::vector<Evaluation>& p,
                                             const std::vector<std::size_t>& front, std::size_t places) {
  const std::size_t n = front.size(), m = p[front[0]].objectives.size();
  if (m != 2 && m != 3) return thin_by_crowding(p, front, places);
  std::vector<std::vector<double>> points;  // the finite ones
  std::vector<std::size_t> slot(n);         // each member's position among them (none: not finite)
  const std::size_t none = n;
  for (std::size_t i = 0; i < n; ++i) {
    const bool finite = all_finite(p[front[i]].objectives);
    slot[i] = finite ? points.size() : none;
    if (finite) points.push_back(p[front[i]].objectives);
  }
  SubsetVolume volume(points, points.empty() ? std::vector<double>(m, 1.0) : reference_beyond(points));
  std::vector<char> alive(points.size(), 1);
  double total = volume(alive, none);
  std::vector<int> computed_at(n, 0);  // the drop count when its contribution was computed
  using Entry = std::pair<double, std::size_t>;  // (contribution, position in front)
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> least;
  for (std::size_t i = 0; i < n; ++i) least.push({slot[i] == none ? 0.0 : total - volume(alive, slot[i]), i});
  std::vector<char> kept(n, 1);
  int drops = 0;
  for (std::size_t remaining = n; remaining > places;) {
    const std::size_t i = least.top().second;
    least.pop();
    if (computed_at[i] == drops || slot[i] == none) {
      kept[i] = 0;
      if (slot[i] != none) alive[slot[i]] = 0;
      --remaining;
      ++drops;
      total = volume(alive, none);
    } else {
      computed_at[i] = drops;
      least.push({total - volume(alive, slot[i]), i});
    }
  }
  std::vector<std::size_t> rest;
  for (std::size_t i = 0; i < n; ++i)
    if (kept[i]) rest.push_back(front[i]);
  return rest;
}

std::vector<std::size_t> select_by_rank_and_crowding(const std::vector<Evaluation>& p,
                                                     std::size_t keep) {
  return select_by_rank(p, keep, [&](const std::vector<std::size_t>& front, std::size_t places) {
    return thin_by_crowding(p, front, places);
  });
}

std::vector<std::size_t> select_by_rank_and_hypervolume(const std::vector<Evaluation>& p,
                                                        std::size_t keep) {
  return select_by_rank(p, keep, [&](const std::vector<std::size_t>& front, std::size_t places) {
    return thin_by_hypervolume(p, front, places);
  });
}

double hypervolume(const std::vector<std::vector<double>>& points,
                   const std::vector<double>& ref) {
  const std::size_t m = ref.size();
  std::vector<std::vector<double>> inside;
  for (const std::vector<double>& p : points) {
    bool ok = p.size() == m;
    for (std::size_t k = 0; ok && k < m; ++k) ok = p[k] < ref[k];
    if (ok) inside.push_back(p);
  }
  if (m == 1) {
    double best = ref[0];
    for (const auto& p : inside) best = std::min(best, p[0]);
    return ref[0] - best;
  }
  if (m == 2 || m == 3) {
    SubsetVolume volume(inside, ref);
    return volume(std::vector<char>(inside.size(), 1), inside.size());
  }
  return std::numeric_limits<double>::quiet_NaN();
}

ObjectiveRange objective_range(const std::vector<std::vector<double>>& points) {
  ObjectiveRange r{points.front(), points.front()};
  for (const auto& p : points)
    for (std::size_t k = 0; k < p.size(); ++k) {
      r.lo[k] = std::min(r.lo[k], p[k]);
      r.hi[k] = std::max(r.hi[k], p[k]);
    }
  return r;
}

std::vector<double> reference_beyond(const std::vector<std::vector<double>>& points) {
  const auto [lo, hi] = objective_range(points);
  std::vector<double> reference(hi.size());
  for (std::size_t k = 0; k < hi.size(); ++k)
    reference[k] = hi[k] + 0.1 * (hi[k] > lo[k] ? hi[k] - lo[k] : std::max(std::abs(hi[k]), 1e-12));
  return reference;
}

std::size_t compromise_point(const std::vector<std::vector<double>>& front) {
  const std::size_t m = front.front().size();
  const auto [lo, hi] = objective_range(front);
  std::size_t best = 0;
  double best_d = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < front.size(); ++i) {
    double d = 0.0;
    for (std::size_t k = 0; k < m; ++k) {
      const double s = hi[k] > lo[k] ? (front[i][k] - lo[k]) / (hi[k] - lo[k]) : 0.0;
      d += s * s;
    }
    if (d < best_d) {
      best_d = d;
      best = i;
    }
  }
  return best;
}

}  // namespace flapir::opt
