// The extremes of a periodic load history between its time steps.
//
// A cycle is simulated at steps_per_cycle samples, but its loads are a continuous function of
// time: their largest sample misses the peak between two samples (at one of the default
// study's optima two samples tied at 35.000 W and the peak between them was 0.11 % higher), and
// which sample is largest changes as a design changes, so that the sampled peak has a kink
// wherever two samples tie. A constraint on it (extremes.power_max_W <= 35 in the default
// study) then has a corner at each tie, and every corner is a local optimum for the optimiser:
// the default study's seeds ended on different ones. The extreme of a continuous interpolant
// through the samples is continuous in the design, differentiable where the extreme is unique,
// and closer to the true peak.
#pragma once

#include <cstddef>

namespace flapir {

struct Extremes {
  double min = 0.0, max = 0.0;
};

// The smallest and largest value of the periodic cubic Catmull-Rom interpolant through
// samples y[0..n) of one or more whole periods (sample n taken as y[0]): on each interval
// between samples k and k + 1, the cubic Hermite polynomial with the central-difference
// slopes (y[k+1] - y[k-1]) / 2 and (y[k+2] - y[k]) / 2 (I. J. Schoenberg's cardinal cubic;
// E. Catmull, R. Rom, 1974). It passes through every sample, so the extremes are at least the
// samples' (equal where the samples rise and fall in straight lines to it); for a smooth
// signal the error is of third order in the step or better (tests/cycle_extremes_test.cpp: a
// two-harmonic signal of range 2.86 at 80 samples per period, any placement of the samples,
// within 1e-5, where its extreme samples miss by up to 2.1e-3). Continuous in every sample.
// n < 3: the samples' own extremes; n = 0: both 0. NaN samples give NaN.
Extremes periodic_extremes(const double* y, std::size_t n);

}  // namespace flapir
