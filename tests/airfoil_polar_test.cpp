// Airfoil polars: XFOIL files as XFOIL writes them, plain columns, unsorted and repeated rows,
// gaps, out-of-range behaviour and the O(1) lookup against a brute-force interpolation.
#include "flapir/physics/airfoil_polar.hpp"
#include "flapir/physics/polar_set.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <random>

#include "flapir/io/input_error.hpp"
#include "flapir/io/polar_reader.hpp"

namespace flapir {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
const std::string kData = std::string(FLAPIR_SOURCE_DIR) + "/tests/data/";

std::string write_temp(const std::string& name, const std::string& text) {
  const std::string path = (std::filesystem::temp_directory_path() / name).string();
  std::ofstream(path) << text;
  return path;
}

// tests/data/naca0012_xfoil.pol: a polar XFOIL 6.99 wrote (see tests/data/README.md).
TEST(AirfoilPolar, ReadsXfoilPolarFile) {
  const auto polar = io::read_polar(kData + "naca0012_xfoil.pol");
  EXPECT_GE(polar->size(), 20u);
  // Symmetric airfoil: zero lift at zero angle; c_l slope near 2 pi * 1.1 (viscous thickness).
  EXPECT_NEAR(polar->zero_lift_alpha(), 0.0, 0.05 * kDeg);
  const PolarPoint p = polar->lookup(2.0 * kDeg);
  EXPECT_NEAR(p.cl_slope / (2 * std::numbers::pi), 1.0, 0.2);
  EXPECT_GT(p.cd, 0.004);
  EXPECT_LT(p.cd, 0.02);
  EXPECT_FALSE(p.out_of_range);
}

TEST(AirfoilPolar, SortsMergesDuplicatesAndReportsGaps) {
  const std::string path = write_temp("flapir_unsorted.dat",
                                      "# alpha cl cd cm\n4 0.44 0.01 0\n0 0 0.008 0\n2 0.22 0.009 0\n"
                                      "0 0.02 0.008 0\n-2 -0.22 0.009 0\n16 1.2 0.05 0\n");
  const auto polar = io::read_polar(path);
  EXPECT_EQ(polar->size(), 5u);
  EXPECT_NEAR(polar->lookup(0.0).cl, 0.01, 1e-15);  // merged: mean of 0 and 0.02
  ASSERT_EQ(polar->notes().size(), 2u);
  EXPECT_NE(polar->notes()[0].find("merged"), std::string::npos);
  EXPECT_NE(polar->notes()[1].find("gap"), std::string::npos);
}

// Outside the table the end values are held, the slope is zero, and the lookup says so.
TEST(AirfoilPolar, HoldsEndValuesOutsideTheTable) {
  const AirfoilPolar polar = AirfoilPolar::thin_airfoil(10.0);
  const PolarPoint hi = polar.lookup(25.0 * kDeg), lo = polar.lookup(-25.0 * kDeg);
  EXPECT_TRUE(hi.out_of_range);
  EXPECT_TRUE(lo.out_of_range);
  EXPECT_NEAR(hi.cl, 2 * std::numbers::pi * 10 * kDeg, 1e-12);
  EXPECT_NEAR(lo.cl, -2 * std::numbers::pi * 10 * kDeg, 1e-12);
  EXPECT_EQ(hi.cl_slope, 0.0);
  EXPECT_TRUE(polar.lookup(std::nan("")).out_of_range);
}

// The bucket lookup equals a linear search on irregular spacing at 10^5 random angles.
TEST(AirfoilPolar, BucketLookupEqualsLinearSearch) {
  std::vector<PolarRow> rows;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  double a = -20.0;
  for (int i = 0; i < 60; ++i) {
    rows.push_back({a, std::sin(a * kDeg * 3), 0.01 + 0.001 * a * a, -0.05 * a * kDeg});
    a += 0.1 + 0.9 * (u(rng) + 1.0);
  }
  const AirfoilPolar polar("irregular", rows);
  for (int i = 0; i < 100000; ++i) {
    const double alpha = (rows.front().alpha_deg + (rows.back().alpha_deg - rows.front().alpha_deg) *
                                                       0.5 * (u(rng) + 1.0)) * kDeg;
    std::size_t k = 0;
    while (rows[k + 1].alpha_deg * kDeg < alpha) ++k;
    const double w = (alpha - rows[k].alpha_deg * kDeg) / ((rows[k + 1].alpha_deg - rows[k].alpha_deg) * kDeg);
    const double expected = rows[k].cl + w * (rows[k + 1].cl - rows[k].cl);
    ASSERT_NEAR(polar.lookup(alpha).cl, expected, 1e-12) << alpha;
  }
}

TEST(AirfoilPolar, BadFilesNameFileAndLine) {
  try {
    io::read_polar(write_temp("flapir_bad.dat", "# alpha cl\n0 0\n2 zero\n"));
    FAIL();
  } catch (const io::InputError& e) {
    EXPECT_EQ(e.line(), 3);
    EXPECT_NE(std::string(e.what()).find("flapir_bad.dat:3"), std::string::npos) << e.what();
  }
  EXPECT_THROW(io::read_polar(write_temp("flapir_one.dat", "0 0 0 0\n")), io::InputError);
  EXPECT_THROW(io::read_polar("/nonexistent/polar.pol"), io::InputError);
  // An XFOIL polar whose header was cut: 9 columns, the 4th CDp, not CM.
  try {
    io::read_polar(write_temp("flapir_cut.pol", "  -2.000  -0.0210   0.00610   0.00192  -0.0024  1.0  1.0\n"
                                                "   0.000   0.2230   0.00590   0.00180  -0.0540  1.0  1.0\n"));
    FAIL();
  } catch (const io::InputError& e) {
    EXPECT_EQ(e.line(), 1);
    EXPECT_NE(e.message().find("without a header line must have the plain columns"), std::string::npos) << e.what();
  }
  try {
    io::read_polar(write_temp("flapir_huge.dat", "# alpha cl\n0 0\n1e300 1\n"));
    FAIL();
  } catch (const io::InputError& e) {
    EXPECT_EQ(e.line(), 3);
    EXPECT_EQ(e.key(), "alpha");
    EXPECT_NE(e.message().find("physical range [-180, 180] deg"), std::string::npos) << e.what();
  }
  EXPECT_THROW(io::read_polar(write_temp("flapir_cl.dat", "0 0\n2 50\n")), io::InputError);
  EXPECT_THROW(io::read_polar(std::filesystem::temp_directory_path().string()), io::InputError);
  try {
    io::read_polar(write_temp("flapir_short.dat", "alpha cd cl\n0 0.01\n"));
    FAIL();
  } catch (const io::InputError& e) {
    EXPECT_EQ(e.line(), 2) << e.what();
  }
}


// Reynolds-number sets (flapir/physics/polar_set.hpp).
namespace set_tests {

std::shared_ptr<const AirfoilPolar> scaled_polar(const std::string& name, double scale,
                                                 const std::vector<double>& angles_deg) {
  std::vector<PolarRow> rows;
  for (const double a : angles_deg)
    rows.push_back({a, scale * std::sin(2.0 * a * kDeg), scale * (0.01 + 0.001 * a * a), -0.01 * scale * a});
  return std::make_shared<const AirfoilPolar>(name, rows);
}

// Members on different angle grids: the resampled tables reproduce each member at its own
// angles and between them (its own piecewise-linear table) and hold its end rows beyond its
// range; the set's range is where both have data.
TEST(ReynoldsPolarSet, ResampledMembersReproduceTheirOwnTables) {
  const auto a = scaled_polar("a", 1.0, {-10, -5, 0, 2, 5, 10, 15});
  const auto b = scaled_polar("b", 2.0, {-12, -6, -1, 3, 4.5, 8, 12});
  const ReynoldsPolarSet set({{3e4, a}, {1e5, b}});
  EXPECT_DOUBLE_EQ(set.alpha_min_rad(), -12 * kDeg);
  EXPECT_DOUBLE_EQ(set.alpha_max_rad(), 15 * kDeg);
  const ReynoldsBracket between = set.bracket(5e4), below = set.bracket(1e4);
  EXPECT_DOUBLE_EQ(between.alpha_min, -10 * kDeg);
  EXPECT_DOUBLE_EQ(between.alpha_max, 12 * kDeg);
  EXPECT_DOUBLE_EQ(below.alpha_min, -10 * kDeg);
  EXPECT_DOUBLE_EQ(below.alpha_max, 15 * kDeg);
  const PolarTable t = set.table();
  for (double deg = -14.0; deg <= 17.0; deg += 0.37) {
    const double x = deg * kDeg;
    for (const auto& [j, polar] : {std::pair{0, a}, std::pair{1, b}}) {
      const PolarPoint p = t.at(t.locate(x), j * set.rows()), q = polar->lookup(x);
      EXPECT_NEAR(p.cl, q.cl, 1e-14) << deg << " member " << j;
      EXPECT_NEAR(p.cd, q.cd, 1e-14) << deg << " member " << j;
      EXPECT_NEAR(p.cm, q.cm, 1e-14) << deg << " member " << j;
      if (!q.out_of_range) {
        EXPECT_NEAR(p.cl_slope, q.cl_slope, 1e-12) << deg << " member " << j;
      }
    }
  }
}

// A set whose members are one polar is that polar bit for bit at every angle: resampled on its
// own angles a polar copies its rows (the angles as its file gave them in degrees), where a
// round trip of the angles through radians had moved some rows by an ulp.
TEST(ReynoldsPolarSet, SetOfOnePolarIsThatPolarBitForBit) {
  const std::shared_ptr<const AirfoilPolar> polar =
      io::read_polar(std::string(FLAPIR_SOURCE_DIR) + "/configs/airfoils/naca8306_re60k.pol");
  const ReynoldsPolarSet set({{3e4, polar}, {6e4, polar}, {1e5, polar}});
  const PolarTable t = set.table();
  ASSERT_EQ(set.rows(), static_cast<int>(polar->size()));
  for (int j = 0; j < 3; ++j) {
    for (int i = 0; i < set.rows(); ++i) {
      ASSERT_EQ(t.alpha[i], polar->table().alpha[i]) << i;
      ASSERT_EQ(t.cm[j * set.rows() + i], polar->table().cm[i]) << i << " member " << j;
    }
  }
  for (int k = 0; k <= 20000; ++k) {
    const double x = (-22.0 + 49.0 * k / 20000.0) * kDeg;
    const PolarPoint q = polar->lookup(x);
    for (int j = 0; j < 3; ++j) {
      const PolarPoint p = t.at(t.locate(x), j * set.rows());
      ASSERT_EQ(p.cl, q.cl) << x;
      ASSERT_EQ(p.cd, q.cd) << x;
      ASSERT_EQ(p.cm, q.cm) << x;
      ASSERT_EQ(p.cl_slope, q.cl_slope) << x;
    }
  }
}

// Between members the coefficients are linear in log Re (at the geometric mean, the average),
// clamped outside the Reynolds range, which is flagged; the flag for angles is the set's range.
TEST(ReynoldsPolarSet, InterpolatesLinearlyInLogReAndClampsOutside) {
  const std::vector<double> angles = {-10, -5, 0, 5, 10};
  const auto a = scaled_polar("a", 1.0, angles), b = scaled_polar("b", 3.0, angles);
  const auto c = scaled_polar("c", 4.0, angles);
  const ReynoldsPolarSet set({{1e4, a}, {1e5, b}, {1e6, c}});
  const PolarTable t = set.table();
  const auto at = [&](double re, double alpha) {
    const ReynoldsBracket br = set.bracket(re);
    return std::pair{BracketTable{t, br.lo, br.hi, br.w, br.alpha_min, br.alpha_max}.lookup(alpha), br};
  };
  const double x = 3.0 * kDeg;
  const double cl_a = a->lookup(x).cl;
  EXPECT_NEAR(at(std::sqrt(1e4 * 1e5), x).first.cl, 2.0 * cl_a, 1e-15);   // halfway in log Re
  EXPECT_NEAR(at(1e4 * std::pow(10.0, 0.25), x).first.cl, 1.5 * cl_a, 1e-15);
  EXPECT_NEAR(at(std::sqrt(1e5 * 1e6), x).first.cl, 3.5 * cl_a, 1e-15);
  EXPECT_NEAR(at(std::sqrt(1e5 * 1e6), x).first.cl_slope,
              0.5 * (b->lookup(x).cl_slope + c->lookup(x).cl_slope), 1e-13);
  EXPECT_EQ(at(1e5, x).first.cl, b->lookup(x).cl);  // at a member: that member
  EXPECT_FALSE(at(1e5, x).second.outside);
  EXPECT_FALSE(at(1e4, x).second.outside);
  EXPECT_FALSE(at(1e6, x).second.outside);
  for (const double re : {0.0, 5e3, std::nan("")}) {
    EXPECT_EQ(at(re, x).first.cl, cl_a) << re;
    EXPECT_TRUE(at(re, x).second.outside) << re;
  }
  EXPECT_EQ(at(3e6, x).first.cl, c->lookup(x).cl);
  EXPECT_TRUE(at(3e6, x).second.outside);
  EXPECT_FALSE(at(3e5, x).first.out_of_range);
  EXPECT_TRUE(at(3e5, 11.0 * kDeg).first.out_of_range);
  EXPECT_TRUE(at(3e5, -11.0 * kDeg).first.out_of_range);
}

TEST(ReynoldsPolarSet, RefusesUnsortedDuplicatedAndMissingReynoldsNumbers) {
  const auto a = scaled_polar("a", 1.0, {-5, 0, 5});
  EXPECT_THROW(ReynoldsPolarSet({{1e5, a}}), std::invalid_argument);
  EXPECT_THROW(ReynoldsPolarSet({{1e5, a}, {1e5, a}}), std::invalid_argument);
  EXPECT_THROW(ReynoldsPolarSet({{1e5, a}, {5e4, a}}), std::invalid_argument);
  EXPECT_THROW(ReynoldsPolarSet({{0.0, a}, {5e4, a}}), std::invalid_argument);
  EXPECT_THROW(ReynoldsPolarSet({{1e4, a}, {5e4, nullptr}}), std::invalid_argument);
  const auto far = scaled_polar("far", 1.0, {10, 15, 20});
  EXPECT_THROW(ReynoldsPolarSet({{1e4, a}, {5e4, far}}), std::invalid_argument);
}

// The Reynolds number and the airfoil from an XFOIL header.
TEST(ReynoldsPolarSet, XfoilHeaderGivesReynoldsNumberAndAirfoil) {
  const io::PolarHeader h = io::read_polar_header(kData + "naca0012_xfoil.pol");
  EXPECT_EQ(h.airfoil, "NACA 0012");
  EXPECT_EQ(h.reynolds, 886000.0);
  const io::PolarHeader plain = io::read_polar_header(write_temp("plain_polar.dat", "0 0\n5 0.5\n"));
  EXPECT_TRUE(plain.airfoil.empty());
  EXPECT_TRUE(std::isnan(plain.reynolds));
}

}  // namespace set_tests

}  // namespace
}  // namespace flapir
