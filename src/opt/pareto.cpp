// Constrained dominance, non-dominated sorting, crowding and hypervolume (see pareto.hpp).
#include "flapir/opt/pareto.hpp"

#include <algorithm>
#include <limits>
#include <numeric>

namespace flapir::opt {

bool dominates(const Evaluation& a, const Evaluation& b) {
  const double va = a.violation(), vb = b.violation();
  if (va == 0.0 && vb > 0.0) return true;
  if (va > 0.0 || vb > 0.0) return va < vb;
  bool better = false;
  for (std::size_t k = 0; k < a.objectives.size(); ++k) {
    if (a.objectives[k] > b.objectives[k]) return false;
    if (a.objectives[k] < b.objectives[k]) better = true;
  }
  return better;
}

std::vector<std::vector<std::size_t>> non_dominated_fronts(const std::vector<Evaluation>& p) {
  const std::size_t n = p.size();
  std::vector<std::vector<std::size_t>> dominated(n);
  std::vector<std::size_t> count(n, 0);
  std::vector<std::vector<std::size_t>> fronts(1);
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = 0; j < n; ++j) {
      if (i == j) continue;
      if (dominates(p[i], p[j])) dominated[i].push_back(j);
      else if (dominates(p[j], p[i])) ++count[i];
    }
    if (count[i] == 0) fronts[0].push_back(i);
  }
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

std::vector<std::size_t> select_by_rank_and_crowding(const std::vector<Evaluation>& p,
                                                     std::size_t keep) {
  std::vector<std::size_t> out;
  for (const std::vector<std::size_t>& front : non_dominated_fronts(p)) {
    if (out.size() + front.size() <= keep) {
      out.insert(out.end(), front.begin(), front.end());
      continue;
    }
    // Partial front: drop the most crowded one at a time (recomputing distances) so that the
    // survivors stay spread along the front.
    std::vector<std::size_t> rest = front;
    while (out.size() + rest.size() > keep) {
      const std::vector<double> d = crowding_distances(p, rest);
      std::size_t worst = 0;
      for (std::size_t i = 1; i < rest.size(); ++i)
        if (d[i] < d[worst]) worst = i;
      rest.erase(rest.begin() + static_cast<std::ptrdiff_t>(worst));
    }
    out.insert(out.end(), rest.begin(), rest.end());
    break;
  }
  return out;
}

namespace {

// Area dominated by 2-D points (already strictly inside the reference box).
double hypervolume_2d(std::vector<std::pair<double, double>> pts, double r0, double r1) {
  std::sort(pts.begin(), pts.end());
  double area = 0.0, best1 = r1;
  for (const auto& [a, b] : pts) {
    if (b < best1) {
      area += (r0 - a) * (best1 - b);
      best1 = b;
    }
  }
  return area;
}

}  // namespace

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
  if (m == 2) {
    std::vector<std::pair<double, double>> pts;
    for (const auto& p : inside) pts.emplace_back(p[0], p[1]);
    return hypervolume_2d(pts, ref[0], ref[1]);
  }
  if (m == 3) {
    // Slice along the third objective: between consecutive f3 levels the dominated region's
    // cross-section is the 2-D hypervolume of the points at or below that level.
    std::sort(inside.begin(), inside.end(),
              [](const auto& a, const auto& b) { return a[2] < b[2]; });
    double volume = 0.0;
    std::vector<std::pair<double, double>> active;
    for (std::size_t i = 0; i < inside.size(); ++i) {
      active.emplace_back(inside[i][0], inside[i][1]);
      const double next = i + 1 < inside.size() ? inside[i + 1][2] : ref[2];
      if (next > inside[i][2]) volume += hypervolume_2d(active, ref[0], ref[1]) * (next - inside[i][2]);
    }
    return volume;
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
