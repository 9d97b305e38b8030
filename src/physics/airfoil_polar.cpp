// Steady airfoil polar with O(1) piecewise-linear lookup.
#include "flapir/physics/airfoil_polar.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>

namespace flapir {

namespace {
constexpr double kDeg = std::numbers::pi / 180.0;
}

AirfoilPolar::AirfoilPolar(std::string name, std::vector<PolarRow> rows) : name_(std::move(name)) {
  for (const PolarRow& r : rows) {
    if (!std::isfinite(r.alpha_deg) || !std::isfinite(r.cl) || !std::isfinite(r.cd) ||
        !std::isfinite(r.cm))
      throw std::invalid_argument(name_ + ": polar values must be finite");
  }
  std::stable_sort(rows.begin(), rows.end(),
                   [](const PolarRow& a, const PolarRow& b) { return a.alpha_deg < b.alpha_deg; });
  std::vector<double> merged_at;
  for (std::size_t i = 0; i < rows.size();) {
    std::size_t j = i;
    double cl = 0, cd = 0, cm = 0;
    while (j < rows.size() && rows[j].alpha_deg == rows[i].alpha_deg) {
      cl += rows[j].cl;
      cd += rows[j].cd;
      cm += rows[j].cm;
      ++j;
    }
    const double count = static_cast<double>(j - i);
    if (j - i > 1) merged_at.push_back(rows[i].alpha_deg);
    alpha_deg_.push_back(rows[i].alpha_deg);
    alpha_.push_back(rows[i].alpha_deg * kDeg);
    cl_.push_back(cl / count);
    cd_.push_back(cd / count);
    cm_.push_back(cm / count);
    i = j;
  }
  if (alpha_.size() < 2)
    throw std::invalid_argument(name_ + ": a polar needs at least 2 distinct angles of attack");

  if (!merged_at.empty()) {
    std::ostringstream os;
    os << "duplicate angles merged (coefficients averaged) at alpha =";
    for (double a : merged_at) os << ' ' << a;
    os << " deg";
    notes_.push_back(os.str());
  }
  const std::size_t n = alpha_.size();
  std::vector<double> spacing;
  for (std::size_t i = 0; i + 1 < n; ++i) spacing.push_back(alpha_[i + 1] - alpha_[i]);
  std::vector<double> sorted = spacing;
  std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
  const double median = sorted[sorted.size() / 2];
  for (std::size_t i = 0; i + 1 < n; ++i) {
    if (spacing[i] > 3.0 * median) {
      std::ostringstream os;
      os << "gap in the polar between alpha = " << alpha_[i] / kDeg << " and "
         << alpha_[i + 1] / kDeg << " deg (interpolated linearly)";
      notes_.push_back(os.str());
    }
  }

  slope_.resize(n - 1);
  for (std::size_t i = 0; i + 1 < n; ++i) slope_[i] = (cl_[i + 1] - cl_[i]) / spacing[i];

  // Uniform buckets no wider than the smallest segment: each bucket starts in a known segment
  // and the lookup moves forward at most one segment.
  const double smallest = *std::min_element(spacing.begin(), spacing.end());
  const double range = alpha_.back() - alpha_.front();
  const auto buckets = static_cast<std::size_t>(
      std::min(1.0e6, std::ceil(range / smallest)) + 1.0);
  bucket_origin_ = alpha_.front();
  bucket_inv_width_ = static_cast<double>(buckets) / range;
  bucket_.resize(buckets + 1);
  std::size_t seg = 0;
  for (std::size_t b = 0; b <= buckets; ++b) {
    const double a = bucket_origin_ + static_cast<double>(b) / bucket_inv_width_;
    while (seg + 2 < n && alpha_[seg + 1] <= a) ++seg;
    bucket_[b] = static_cast<int>(seg);
  }
  last_bucket_ = static_cast<int>(buckets);
  last_segment_ = static_cast<int>(n - 2);
}

AirfoilPolar AirfoilPolar::thin_airfoil(double limit_deg) {
  std::vector<PolarRow> rows;
  for (double a : {-limit_deg, 0.0, limit_deg})
    rows.push_back({a, 2.0 * std::numbers::pi * a * kDeg, 0.0, 0.0});
  return AirfoilPolar("thin-airfoil 2 pi", rows);
}

double AirfoilPolar::zero_lift_alpha() const {
  // The crossing where c_l rises through zero nearest to alpha = 0 (a table over -180..180 deg
  // also crosses zero near +-180 deg and, falling, near +-90 deg).
  double best = std::nan("");
  for (std::size_t i = 0; i + 1 < alpha_.size(); ++i) {
    if (cl_[i] <= 0.0 && cl_[i + 1] > 0.0) {
      const double a = alpha_[i] - cl_[i] / slope_[i];
      if (!(std::abs(a) >= std::abs(best))) best = a;
    }
  }
  return best;
}

}  // namespace flapir
