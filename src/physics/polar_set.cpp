// Reynolds-number polar sets: resampling on a common angle grid and the log-Re bracket.
#include "flapir/physics/polar_set.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>

namespace flapir {

StackedPolars::StackedPolars(std::vector<std::shared_ptr<const AirfoilPolar>> polars)
    : polars_(std::move(polars)) {
  if (polars_.empty()) throw std::logic_error("no polars to stack");
  const PolarTable first = polars_.front()->table();
  rows_ = first.last_row + 1;
  for (const auto& p : polars_) {
    const PolarTable t = p->table();
    if (t.last_row != first.last_row || !std::equal(t.alpha, t.alpha + rows_, first.alpha))
      throw std::logic_error("stacked polars must share their angle rows");
    cl_.insert(cl_.end(), t.cl, t.cl + rows_);
    cd_.insert(cd_.end(), t.cd, t.cd + rows_);
    cm_.insert(cm_.end(), t.cm, t.cm + rows_);
    slope_.insert(slope_.end(), t.slope, t.slope + rows_ - 1);
    slope_.push_back(0.0);  // padding: polar j's slopes start at j * rows_
  }
}

PolarTable StackedPolars::table() const {
  PolarTable t = polars_.front()->table();  // the shared angles and their index
  t.cl = cl_.data();
  t.cd = cd_.data();
  t.cm = cm_.data();
  t.slope = slope_.data();
  return t;
}

void ReynoldsBrackets::assign(std::size_t n) {
  lo.assign(n, 0);
  hi.assign(n, 0);
  for (std::vector<double>* v : {&w, &alpha_min, &alpha_max}) v->assign(n, 0.0);
}

void ReynoldsBrackets::set(std::size_t i, const ReynoldsBracket& b) {
  lo[i] = b.lo;
  hi[i] = b.hi;
  w[i] = b.w;
  alpha_min[i] = b.alpha_min;
  alpha_max[i] = b.alpha_max;
}

std::shared_ptr<const AirfoilPolar> resample(const AirfoilPolar& polar, const std::vector<double>& grid_deg) {
  // The polar's own rows are copied (its angles in degrees, as it was given them, and its
  // coefficients), so that resampled on its own angles a polar is itself bit for bit; the
  // other angles are interpolated.
  constexpr double kDegree = std::numbers::pi / 180.0;
  const PolarTable table = polar.table();
  const std::vector<double>& own = polar.alpha_deg();
  std::vector<PolarRow> rows;
  std::size_t next = 0;  // the polar's first row at or above the grid's angle
  for (const double a : grid_deg) {
    while (next < own.size() && own[next] < a) ++next;
    if (next < own.size() && own[next] == a) {
      rows.push_back({a, table.cl[next], table.cd[next], table.cm[next]});
    } else {
      const PolarPoint p = polar.lookup(a * kDegree);
      rows.push_back({a, p.cl, p.cd, p.cm});
    }
  }
  return std::make_shared<const AirfoilPolar>(polar.name(), rows);
}

ReynoldsPolarSet::ReynoldsPolarSet(std::vector<ReynoldsPolar> members) : members_(std::move(members)) {
  if (members_.size() < 2)
    throw std::invalid_argument("a Reynolds-number set needs at least 2 polars");
  for (std::size_t j = 0; j < members_.size(); ++j) {
    const ReynoldsPolar& m = members_[j];
    const std::string where = "polar " + std::to_string(j);
    if (!m.polar) throw std::invalid_argument(where + " is missing");
    if (!(std::isfinite(m.reynolds) && m.reynolds > 0.0))
      throw std::invalid_argument(where + ": the Reynolds number must be finite and > 0");
    if (j > 0 && !(m.reynolds > members_[j - 1].reynolds))
      throw std::invalid_argument(where + ": Reynolds numbers must increase strictly (" +
                                  std::to_string(members_[j - 1].reynolds) + " then " +
                                  std::to_string(m.reynolds) + ")");
    log_re_.push_back(std::log(m.reynolds));
  }
  // The common grid: every member's angles (deg, as the files give them, so that equal angles
  // merge exactly).
  std::vector<double> grid;
  alpha_min_ = 1e300;
  alpha_max_ = -1e300;
  for (std::size_t j = 0; j < members_.size(); ++j) {
    const AirfoilPolar& p = *members_[j].polar;
    grid.insert(grid.end(), p.alpha_deg().begin(), p.alpha_deg().end());
    alpha_min_ = std::min(alpha_min_, p.alpha_min_rad());
    alpha_max_ = std::max(alpha_max_, p.alpha_max_rad());
    if (j > 0 && !(std::min(p.alpha_max_rad(), members_[j - 1].polar->alpha_max_rad()) >
                   std::max(p.alpha_min_rad(), members_[j - 1].polar->alpha_min_rad())))
      throw std::invalid_argument("polar " + std::to_string(j) + ": its angle range does not overlap polar " +
                                  std::to_string(j - 1) + "'s");
  }
  std::sort(grid.begin(), grid.end());
  grid.erase(std::unique(grid.begin(), grid.end()), grid.end());
  grid_deg_ = grid;
  std::vector<std::shared_ptr<const AirfoilPolar>> resampled;
  for (const ReynoldsPolar& m : members_) resampled.push_back(resample(*m.polar, grid));
  stacked_ = StackedPolars(std::move(resampled));
  std::ostringstream os;
  os << members_.front().polar->name() << " .. " << members_.back().polar->name() << " ("
     << members_.size() << " polars, Re " << reynolds_min() << " - " << reynolds_max() << ")";
  name_ = os.str();
}


ReynoldsBracket ReynoldsPolarSet::bracket(double reynolds) const {
  const std::size_t last = members_.size() - 1;
  const int rows = stacked_.rows();
  const auto alone = [&](std::size_t j, bool outside) {
    const AirfoilPolar& p = *members_[j].polar;
    const int offset = static_cast<int>(j) * rows;
    return ReynoldsBracket{offset, offset, 0.0, outside, p.alpha_min_rad(), p.alpha_max_rad()};
  };
  if (!(reynolds > members_.front().reynolds))
    return alone(0, !(reynolds == members_.front().reynolds));
  if (reynolds >= members_.back().reynolds) return alone(last, reynolds > members_.back().reynolds);
  std::size_t j = 0;
  while (members_[j + 1].reynolds <= reynolds) ++j;
  const double w = (std::log(reynolds) - log_re_[j]) / (log_re_[j + 1] - log_re_[j]);
  const AirfoilPolar &a = *members_[j].polar, &b = *members_[j + 1].polar;
  return {static_cast<int>(j) * rows, static_cast<int>(j + 1) * rows, w, false,
          std::max(a.alpha_min_rad(), b.alpha_min_rad()), std::min(a.alpha_max_rad(), b.alpha_max_rad())};
}

}  // namespace flapir
