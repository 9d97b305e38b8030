// Steady airfoil polar: c_l, c_d, c_m against angle of attack, with fast lookup.
//
// Out-of-range behaviour (documented contract): outside [alpha_min, alpha_max] the coefficients
// are held at the end values (c_l slope 0) and the lookup reports `out_of_range`; the solver
// counts such lookups and the summary reports their fraction.
#pragma once

#include <string>
#include <vector>

#include "flapir/physics/detail/fast_math.hpp"

namespace flapir {

// Coefficients at one angle. `cl_slope` is dc_l/dalpha (1/rad) of the interpolant.
struct PolarPoint {
  double cl = 0.0;
  double cd = 0.0;
  double cm = 0.0;  // about the quarter chord, positive nose-up
  double cl_slope = 0.0;
  bool out_of_range = false;
};

// One tabulated row, angle in degrees.
struct PolarRow {
  double alpha_deg = 0.0;
  double cl = 0.0;
  double cd = 0.0;
  double cm = 0.0;
};

// The tables of an AirfoilPolar as raw arrays, for lookups inside vectorised element loops
// (copied into locals there, so that nothing is reloaded per element). Valid while the polar
// lives.
struct PolarTable {
  const double *alpha, *cl, *cd, *cm, *slope;  // rows (rad), and c_l slope per segment
  const int* bucket;                           // segment at the start of each bucket
  double bucket_origin, bucket_inv_width;
  int last_bucket, last_segment, last_row;

  // Where an angle lies in the table: segment i (rows i, i + 1), weight w of row i + 1, and
  // whether it is below the first row or above the last (then held there).
  struct Segment {
    int i;
    double w;
    bool below, above;
  };
  Segment locate(double angle) const;
  // The coefficients at a located angle: of this table, or of another with the same rows
  // (dynamic stall's separation curve), or of the member whose rows start at `offset` in a
  // stacked table (ReynoldsPolarSet). Branch-free.
  PolarPoint at(const Segment& s, int offset = 0) const;
  // Linear interpolation at `angle` (rad): AirfoilPolar::lookup's contract, at(locate(angle)).
  FLAPIR_ALWAYS_INLINE PolarPoint lookup(double angle) const { return at(locate(angle)); }
};

class AirfoilPolar {
 public:
  // Builds a polar from rows in any order. Rows with equal angles are merged (coefficients
  // averaged). Throws std::invalid_argument when fewer than 2 distinct angles remain or a value
  // is not finite. `name` identifies the polar in messages (a file path or a label).
  AirfoilPolar(std::string name, std::vector<PolarRow> rows);

  // The thin-airfoil polar c_l = 2 pi alpha, c_d = 0, c_m = 0 over [-limit, +limit] degrees.
  static AirfoilPolar thin_airfoil(double limit_deg = 30.0);

  // Linear interpolation at alpha (rad). O(1): a uniform bucket index locates the segment.
  // Allocates nothing.
  PolarPoint lookup(double alpha_rad) const { return table().lookup(alpha_rad); }
  // The tables as raw arrays (for vectorised loops).
  PolarTable table() const;

  const std::string& name() const { return name_; }
  double alpha_min_rad() const { return alpha_.front(); }
  double alpha_max_rad() const { return alpha_.back(); }
  // Number of distinct angles after merging.
  std::size_t size() const { return alpha_.size(); }
  // The distinct angles (deg) as the rows gave them, increasing: table().alpha[i] is
  // alpha_deg()[i] * pi / 180.
  const std::vector<double>& alpha_deg() const { return alpha_deg_; }
  // Angles (deg) that had duplicates merged, and gaps wider than 3x the median spacing,
  // as human-readable notes (empty when the table is clean).
  const std::vector<std::string>& notes() const { return notes_; }
  // Angle of zero lift (rad) by interpolation: where c_l rises through zero, the crossing
  // nearest to alpha = 0; NaN if there is none.
  double zero_lift_alpha() const;

 private:
  std::string name_;
  std::vector<double> alpha_, cl_, cd_, cm_, slope_;
  std::vector<double> alpha_deg_;
  std::vector<int> bucket_;  // segment index at the start of each uniform bucket
  double bucket_origin_ = 0.0, bucket_inv_width_ = 0.0;
  int last_bucket_ = 0, last_segment_ = 0;
  std::vector<std::string> notes_;
};

inline PolarTable AirfoilPolar::table() const {
  return {alpha_.data(),
          cl_.data(),
          cd_.data(),
          cm_.data(),
          slope_.data(),
          bucket_.data(),
          bucket_origin_,
          bucket_inv_width_,
          last_bucket_,
          last_segment_,
          static_cast<int>(alpha_.size()) - 1};
}

FLAPIR_ALWAYS_INLINE PolarTable::Segment PolarTable::locate(double a_in) const {
  // Every table read is unconditional and in bounds, and the results are picked with
  // detail::select: a read the compiler made conditional would be a masked gather, which it
  // does not vectorise.
  const double lo = alpha[0], hi = alpha[last_row];
  const bool below = !(a_in >= lo);  // also NaN: held at the first row
  const bool above = a_in > hi;
  const double a = below ? lo : (above ? hi : a_in);
  const int b = static_cast<int>((a - bucket_origin) * bucket_inv_width);
  const int start = bucket[b < last_bucket ? b : last_bucket];
  // A bucket is narrower than every segment: the angle lies in its first segment or the next.
  const double next = alpha[start + 1];
  // (Integer arithmetic, not a select: the compiler would turn alpha[i] below into a
  // conditional load reusing `next`.)
  const int i = start + (static_cast<int>(start < last_segment) & static_cast<int>(next < a));
  return {i, (a - alpha[i]) / (alpha[i + 1] - alpha[i]), below, above};
}

FLAPIR_ALWAYS_INLINE PolarPoint PolarTable::at(const Segment& s, int offset) const {
  const int i = offset + s.i, first = offset, last = offset + last_row;
  const double w = s.w;
  const double cl_in = cl[i] + w * (cl[i + 1] - cl[i]);
  const double cd_in = cd[i] + w * (cd[i + 1] - cd[i]);
  const double cm_in = cm[i] + w * (cm[i + 1] - cm[i]);
  const double slope_in = slope[i];
  // An outside angle holds the first or the last row.
  const bool out = s.below || s.above;
  using detail::select;
  return {select(out, select(s.below, cl[first], cl[last]), cl_in),
          select(out, select(s.below, cd[first], cd[last]), cd_in),
          select(out, select(s.below, cm[first], cm[last]), cm_in), select(out, 0.0, slope_in), out};
}

}  // namespace flapir
