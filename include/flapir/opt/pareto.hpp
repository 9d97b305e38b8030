// Pareto machinery: constrained dominance, non-dominated sorting, crowding, hypervolume.
//
// References
//  [1] K. Deb, A. Pratap, S. Agarwal, T. Meyarivan, "A fast and elitist multiobjective genetic
//      algorithm: NSGA-II", IEEE TEC 6(2), 2002 (sorting, crowding, constrained dominance).
//  [2] N. Beume, C. M. Fonseca, M. Lopez-Ibanez, L. Paquete, J. Vahrenhold, "On the
//      complexity of computing the hypervolume indicator", IEEE TEC 13(5), 2009 (the
//      O(n log n) sweep in three objectives).
//  [3] N. Beume, B. Naujoks, M. Emmerich, "SMS-EMOA: multiobjective selection based on
//      dominated hypervolume", EJOR 181(3), 2007 (truncation by hypervolume contribution).
#pragma once

#include <vector>

#include "flapir/opt/problem.hpp"

namespace flapir::opt {

// a dominates b under Deb's constrained dominance: a feasible design beats an infeasible one;
// between infeasible ones the smaller violation wins; between feasible ones Pareto dominance
// (no objective worse, at least one better).
bool dominates(const Evaluation& a, const Evaluation& b);

// Fronts of non-dominated sorting (indices into `points`), best front first.
std::vector<std::vector<std::size_t>> non_dominated_fronts(const std::vector<Evaluation>& points);

// Crowding distance of each member of `front` (same order; boundary points infinite).
std::vector<double> crowding_distances(const std::vector<Evaluation>& points,
                                       const std::vector<std::size_t>& front);

// The members of `front` (indices into `points`, one non-dominated front) left, in their order,
// after dropping down to `keep` of them one at a time. By crowding: the most crowded goes,
// distances recomputed after each drop (ties by position). By hypervolume contribution [3]: the
// one whose loss shrinks the front's hypervolume least goes, contributions recomputed after each
// drop (exact and greedy), against reference_beyond() the front's finite points, so the extreme
// points stay unless they add almost nothing; ties go to the lower position, points with a
// non-finite objective go first, more than 3 objectives are thinned by crowding.
std::vector<std::size_t> thin_by_crowding(const std::vector<Evaluation>& points,
                                          std::vector<std::size_t> front, std::size_t keep);
std::vector<std::size_t> thin_by_hypervolume(const std::vector<Evaluation>& points,
                                             const std::vector<std::size_t>& front, std::size_t keep);

// Indices of the `keep` best points by front rank, the front that does not fit whole thinned by
// crowding or by hypervolume contribution (above).
std::vector<std::size_t> select_by_rank_and_crowding(const std::vector<Evaluation>& points,
                                                     std::size_t keep);
std::vector<std::size_t> select_by_rank_and_hypervolume(const std::vector<Evaluation>& points,
                                                        std::size_t keep);

// Hypervolume dominated by `points` (objective vectors; pass feasible ones) up to `reference`
// (all objectives minimised), exact for 1, 2 and 3 objectives (O(n log n) [2]); points not
// strictly better than the reference in every objective contribute nothing. Returns NaN for
// more than 3 objectives.
double hypervolume(const std::vector<std::vector<double>>& points,
                   const std::vector<double>& reference);

// Smallest and largest value of each objective over `points` (non-empty, equal sizes).
struct ObjectiveRange {
  std::vector<double> lo, hi;
};
ObjectiveRange objective_range(const std::vector<std::vector<double>>& points);

// A reference point just beyond `points` (non-empty): each objective's worst value plus a
// tenth of its range, or of |worst| (at least 1e-12) where the range is 0.
std::vector<double> reference_beyond(const std::vector<std::vector<double>>& points);

// Index of the compromise point of a non-empty front: the one nearest (Euclidean) to the
// ideal point after scaling each objective to [0, 1] over the front.
std::size_t compromise_point(const std::vector<std::vector<double>>& front);

}  // namespace flapir::opt
