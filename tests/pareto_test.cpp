// Constrained dominance, non-dominated sorting, crowding distance, truncation by hypervolume
// contribution and hypervolume on small cases worked out by hand or counted independently.
#include "flapir/opt/pareto.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "flapir/opt/random.hpp"

namespace flapir::opt {
namespace {

Evaluation point(std::vector<double> f, std::vector<double> g = {}) {
  Evaluation e;
  e.objectives = std::move(f);
  e.constraints = std::move(g);
  return e;
}

TEST(Pareto, ConstrainedDominance) {
  EXPECT_TRUE(dominates(point({1, 1}), point({2, 1})));
  EXPECT_FALSE(dominates(point({1, 1}), point({1, 1})));
  EXPECT_FALSE(dominates(point({1, 2}), point({2, 1})));
  // Feasible beats infeasible whatever the objectives; smaller violation among infeasible.
  EXPECT_TRUE(dominates(point({9, 9}, {-1}), point({0, 0}, {0.5})));
  EXPECT_TRUE(dominates(point({9, 9}, {0.1}), point({0, 0}, {0.5})));
  Evaluation failed = point({0, 0});
  failed.ok = false;
  EXPECT_TRUE(dominates(point({9, 9}, {}), failed));
  EXPECT_EQ(failed.violation(), std::numeric_limits<double>::infinity());
}

TEST(Pareto, FrontsAndCrowding) {
  const std::vector<Evaluation> p = {point({1, 4}), point({2, 2}), point({4, 1}), point({3, 3}),
                                     point({5, 5})};
  const auto fronts = non_dominated_fronts(p);
  ASSERT_EQ(fronts.size(), 3u);
  EXPECT_EQ(fronts[0], (std::vector<std::size_t>{0, 1, 2}));
  EXPECT_EQ(fronts[1], (std::vector<std::size_t>{3}));
  EXPECT_EQ(fronts[2], (std::vector<std::size_t>{4}));
  const auto d = crowding_distances(p, fronts[0]);
  EXPECT_TRUE(std::isinf(d[0]));
  EXPECT_TRUE(std::isinf(d[2]));
  EXPECT_DOUBLE_EQ(d[1], (4.0 - 1.0) / 3.0 + (4.0 - 1.0) / 3.0);
  EXPECT_EQ(select_by_rank_and_crowding(p, 4), (std::vector<std::size_t>{0, 1, 2, 3}));
  EXPECT_EQ(select_by_rank_and_crowding(p, 2), (std::vector<std::size_t>{0, 2}));
}

TEST(Pareto, HypervolumeExactIn1To3Objectives) {
  EXPECT_DOUBLE_EQ(hypervolume({{0.25}, {0.5}}, {1.0}), 0.75);
  // Staircase of three points against (4, 4): 3x1 + 2x1 + 1x1 = 6... (1,3),(2,2),(3,1).
  EXPECT_DOUBLE_EQ(hypervolume({{1, 3}, {2, 2}, {3, 1}}, {4, 4}), 6.0);
  // Dominated and outside points add nothing.
  EXPECT_DOUBLE_EQ(hypervolume({{1, 3}, {2, 2}, {3, 1}, {3, 3}, {5, 0}}, {4, 4}), 6.0);
  // 3-D: a unit cube corner point against (2, 2, 2) dominates 1; two points overlap.
  EXPECT_DOUBLE_EQ(hypervolume({{1, 1, 1}}, {2, 2, 2}), 1.0);
  EXPECT_DOUBLE_EQ(hypervolume({{0, 1, 1}, {1, 0, 1}}, {2, 2, 2}), 2.0 + 2.0 - 1.0);
  EXPECT_DOUBLE_EQ(hypervolume({{0, 0, 1}, {1, 1, 0}}, {2, 2, 2}), 4.0 + 2.0 - 1.0);
  EXPECT_TRUE(std::isnan(hypervolume({{0, 0, 0, 0}}, {1, 1, 1, 1})));
}

// Truncation by hypervolume contribution, worked by hand: the front (1, 4.5), (2, 2), (4, 1) has
// the reference (4 + 0.3, 4.5 + 0.35); the exclusive areas are 1 x 0.35, 2 x 2.5 and 0.3 x 1, so
// (4, 1) goes first, then (1, 4.5) (0.35 against 2.3 x 2.5).
TEST(Pareto, TruncatesByHypervolumeContribution) {
  const std::vector<Evaluation> p = {point({1, 4.5}), point({2, 2}), point({4, 1}), point({3, 3}),
                                     point({5, 5})};
  EXPECT_EQ(select_by_rank_and_hypervolume(p, 4), (std::vector<std::size_t>{0, 1, 2, 3}));
  EXPECT_EQ(select_by_rank_and_hypervolume(p, 2), (std::vector<std::size_t>{0, 1}));
  EXPECT_EQ(select_by_rank_and_hypervolume(p, 1), (std::vector<std::size_t>{1}));
  // A repeated point adds nothing: one copy goes first.
  const std::vector<Evaluation> twice = {point({2, 2}), point({1, 3}), point({2, 2}), point({3, 1})};
  EXPECT_EQ(select_by_rank_and_hypervolume(twice, 3), (std::vector<std::size_t>{1, 2, 3}));
}

// The 3-D sweep against an independent exact count: the grid of the points' own coordinates,
// each cell counted when a point dominates its lower corner (random points, some on the unit
// sphere, some dominated, some outside the reference box).
TEST(Pareto, HypervolumeSweepMatchesTheGridIn3D) {
  Random rng(7, 0, 0);
  std::vector<std::vector<double>> pts;
  for (int i = 0; i < 40; ++i) {
    std::vector<double> v = {rng.normal(), rng.normal(), rng.normal()};
    const double r = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]) / (i % 3 == 0 ? 1.3 : 1.0);
    for (double& c : v) c = std::abs(c) / r;
    pts.push_back(v);
  }
  const std::vector<double> ref = {1.05, 1.05, 1.05};
  std::vector<double> axes[3];
  for (int k = 0; k < 3; ++k) {
    axes[k] = {ref[k]};
    for (const auto& q : pts)
      if (q[k] < ref[k]) axes[k].push_back(q[k]);
    std::sort(axes[k].begin(), axes[k].end());
  }
  double grid = 0.0;
  for (std::size_t a = 0; a + 1 < axes[0].size(); ++a)
    for (std::size_t b = 0; b + 1 < axes[1].size(); ++b)
      for (std::size_t c = 0; c + 1 < axes[2].size(); ++c) {
        const double corner[3] = {axes[0][a], axes[1][b], axes[2][c]};
        bool dominated = false;
        for (const auto& q : pts)
          dominated = dominated || (q[0] <= corner[0] && q[1] <= corner[1] && q[2] <= corner[2]);
        if (dominated)
          grid += (axes[0][a + 1] - axes[0][a]) * (axes[1][b + 1] - axes[1][b]) * (axes[2][c + 1] - axes[2][c]);
      }
  EXPECT_GT(grid, 0.1);
  EXPECT_NEAR(hypervolume(pts, ref), grid, 1e-12);
}

}  // namespace
}  // namespace flapir::opt
