// Constrained dominance, non-dominated sorting, crowding distance and hypervolume on small
// cases worked out by hand.
#include "flapir/opt/pareto.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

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

}  // namespace
}  // namespace flapir::opt
