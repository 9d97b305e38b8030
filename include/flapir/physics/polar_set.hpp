// Reynolds-number polar sets: one airfoil's polars at several Reynolds numbers, interpolated by
// each blade element's instantaneous Reynolds number (model.md §2; past the thesis, which uses
// one polar per wing).
//
// How: an element at Reynolds number Re = rho U c / mu (U its relative speed in the section
// plane, c its chord, mu the air's dynamic viscosity) takes its coefficients linearly in log Re
// between the two members whose Reynolds numbers bracket Re, and those of the first or the last
// member outside the set's range (clamped; such element-steps are counted and reported). Every
// coefficient is interpolated the same way, the c_l slope with it, so that the lifting line's
// Newton iteration sees the derivative of what it solves.
//
// The members are resampled on one angle grid, the union of their angles: within a member's own
// angle range the resampled table is the member's own piecewise-linear one, beyond it the member
// is held at its end row, as a single polar is. One location of an angle then serves every
// member. An element's angle is out of the polar (counted, warned about) when it lies outside
// the range of either member it interpolates between (XFOIL's tables end at different angles
// at different Reynolds numbers).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "flapir/physics/airfoil_polar.hpp"

namespace flapir {

// Polars with the same angle rows, stacked into one table: polar j's coefficient rows are rows
// [j * rows(), (j + 1) * rows()) of table()'s arrays (and its c_l slopes start at j * rows());
// the angles and their index are shared. For lookups whose polar differs from element to
// element inside one vectorised loop.
class StackedPolars {
 public:
  StackedPolars() = default;
  // Throws std::logic_error when the polars' angle rows differ (or there are none).
  explicit StackedPolars(std::vector<std::shared_ptr<const AirfoilPolar>> polars);
  PolarTable table() const;
  int rows() const { return rows_; }
  const AirfoilPolar& polar(std::size_t j) const { return *polars_[j]; }

 private:
  std::vector<std::shared_ptr<const AirfoilPolar>> polars_;
  std::vector<double> cl_, cd_, cm_, slope_;
  int rows_ = 0;
};

// One member of a set: a polar and the Reynolds number it was computed or measured at.
struct ReynoldsPolar {
  double reynolds = 0.0;
  std::shared_ptr<const AirfoilPolar> polar;
};

// Where a Reynolds number lies in a set: the rows of the members below and above it in the
// stacked table (offsets, multiples of rows()), the weight of the upper one in log Re, whether
// it lies outside the set's Reynolds range (then lo == hi, weight 0), and the angle range (rad)
// where both members have data.
struct ReynoldsBracket {
  int lo = 0, hi = 0;
  double w = 0.0;
  bool outside = false;
  double alpha_min = 0.0, alpha_max = 0.0;
};

// `polar` on the angles `grid_deg` (deg): its own interpolant there, held at its end rows
// outside its range.
std::shared_ptr<const AirfoilPolar> resample(const AirfoilPolar& polar, const std::vector<double>& grid_deg);

// One element's view of a stacked table (a ReynoldsPolarSet's, or dynamic stall's separation
// curves stacked alike) at its Reynolds bracket: the coefficients of members lo and hi (row
// offsets) interpolated with weight w of hi, out of range outside [alpha_min, alpha_max] (rad).
// The same interface as PolarTable (locate, at, lookup). Branch-free.
struct BracketTable {
  PolarTable stacked;
  int lo = 0, hi = 0;
  double w = 0.0, alpha_min = 0.0, alpha_max = 0.0;

  struct Segment {
    PolarTable::Segment at;
    bool out;
  };
  FLAPIR_ALWAYS_INLINE Segment locate(double alpha) const {
    const bool out = !(alpha >= alpha_min) | (alpha > alpha_max);
    return {stacked.locate(alpha), out};
  }
  FLAPIR_ALWAYS_INLINE PolarPoint at(const Segment& s) const {
    const PolarPoint a = stacked.at(s.at, lo), b = stacked.at(s.at, hi);
    return {a.cl + w * (b.cl - a.cl), a.cd + w * (b.cd - a.cd), a.cm + w * (b.cm - a.cm),
            a.cl_slope + w * (b.cl_slope - a.cl_slope), s.out};
  }
  FLAPIR_ALWAYS_INLINE PolarPoint lookup(double alpha) const { return at(locate(alpha)); }
};

// Every element's bracket at one step, one array per ReynoldsBracket field (for the vectorised
// element loops).
struct ReynoldsBrackets {
  std::vector<int> lo, hi;
  std::vector<double> w, alpha_min, alpha_max;
  void assign(std::size_t n);
  void set(std::size_t i, const ReynoldsBracket& b);
  // Element i's view of `stacked` at its bracket.
  BracketTable table(const PolarTable& stacked, std::size_t i) const {
    return {stacked, lo[i], hi[i], w[i], alpha_min[i], alpha_max[i]};
  }
};

class ReynoldsPolarSet {
 public:
  // Builds the set. Throws std::invalid_argument (message naming the member by index) for fewer
  // than 2 members, a missing polar, a Reynolds number that is not finite and > 0, or Reynolds
  // numbers that do not increase strictly.
  explicit ReynoldsPolarSet(std::vector<ReynoldsPolar> members);

  const std::vector<ReynoldsPolar>& members() const { return members_; }
  // The members resampled on the common grid, stacked (member j's rows at offset j * rows()).
  PolarTable table() const { return stacked_.table(); }
  int rows() const { return stacked_.rows(); }
  // Where any member has data (rad): the union of their angle ranges.
  double alpha_min_rad() const { return alpha_min_; }
  double alpha_max_rad() const { return alpha_max_; }
  double reynolds_min() const { return members_.front().reynolds; }
  double reynolds_max() const { return members_.back().reynolds; }
  // "<first polar> .. <last polar> (N polars, Re a - b)", for messages and summaries.
  const std::string& name() const { return name_; }

  // Where `reynolds` (>= 0; 0 and NaN count as below the range) lies. Allocates nothing.
  ReynoldsBracket bracket(double reynolds) const;
  // The common angle grid (deg, increasing).
  const std::vector<double>& grid_deg() const { return grid_deg_; }

 private:
  std::vector<ReynoldsPolar> members_;
  std::vector<double> log_re_;
  std::vector<double> grid_deg_;
  StackedPolars stacked_;  // the members resampled on the common grid
  double alpha_min_ = 0.0, alpha_max_ = 0.0;
  std::string name_;
};


}  // namespace flapir
