// The vectorised blade-element loops: every element of a SectionArray gets exactly (bit for
// bit) the result of the same element advanced alone, over a mix of conditions that exercises
// every select of the loops: a real XFOIL polar entered and left at both ends, reversed flow
// (the angle unwrapped across +-pi), an element at rest (speed below kSpeedFloor), chords from
// 1 mm to 0.3 m. 37 elements: full vectors and a remainder.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "flapir/io/polar_reader.hpp"
#include "flapir/physics/polar_set.hpp"
#include "flapir/physics/unsteady_section.hpp"

namespace flapir {
namespace {

// Element k's kinematics at step j: a stream at a per-element angle, swinging by up to
// 200 deg for some elements (reversed flow), plus plunge and pitch rates.
SectionInput kinematics(int k, int j, double dt) {
  const double t = j * dt, w = 2.0 * std::numbers::pi * (3.0 + k);
  const double speed = k == 5 ? 0.0 : 0.5 + 0.7 * k;  // element 5 at rest
  const double swing = (k % 4 == 0 ? 3.5 : 0.3) * std::sin(w * t);
  const double angle = 0.05 * k - 0.8 + swing;
  SectionInput in;
  in.w_c = -speed * std::cos(angle);
  in.w_n = speed * std::sin(angle);
  in.w_n_rate = speed * w * std::cos(w * t) * (k % 3);
  in.alpha_rate = 0.1 * w * std::cos(w * t + k);
  in.alpha_acc = -0.1 * w * w * std::sin(w * t + k);
  return in;
}

TEST(SectionArray, EveryElementEqualsTheSameElementAdvancedAloneBitForBit) {
  const std::shared_ptr<const AirfoilPolar> polar =
      io::read_polar(std::string(FLAPIR_SOURCE_DIR) + "/configs/airfoils/naca8306_inviscid.pol");
  constexpr int kElements = 37;
  SectionParameters common;
  common.pitch_axis = 0.3;
  common.moment_axis = 0.45;
  common.density = 1.1;
  common.polar = polar.get();
  std::vector<double> chords;
  std::vector<UnsteadySection> alone;
  for (int k = 0; k < kElements; ++k) {
    SectionParameters p = common;
    p.chord = 0.001 + 0.3 * k / (kElements - 1);
    chords.push_back(p.chord);
    alone.emplace_back(p);
  }
  SectionArray together(chords, common);
  std::vector<double> induced(kElements);
  const std::vector<double> ones(kElements, 1.0);  // the quasi-steady line's speed ratio
  const double dt = 2e-4;
  int outside = 0, reversed = 0;
  for (int j = 0; j < 400; ++j) {
    SectionInputArrays& in = together.inputs();
    for (int k = 0; k < kElements; ++k) {
      const SectionInput e = kinematics(k, j, dt);
      in.w_c[k] = e.w_c;
      in.w_n[k] = e.w_n;
      in.w_n_rate[k] = e.w_n_rate;
      in.alpha_rate[k] = e.alpha_rate;
      in.alpha_acc[k] = e.alpha_acc;
      induced[k] = 0.01 * std::sin(0.1 * j + k);
      if (j == 0) {
        alone[k].start(e);
      } else {
        alone[k].advance(e, dt);
      }
    }
    if (j == 0) {
      together.start();
    } else {
      together.advance(dt);
    }
    const int out_of_range = together.compute_loads(induced.data(), ones.data());
    const SectionLoadArrays& l = together.loads();
    int outside_alone = 0;
    for (int k = 0; k < kElements; ++k) {
      const SectionLoads a = alone[k].loads(induced[k]);
      outside_alone += a.out_of_range ? 1 : 0;
      reversed += std::abs(alone[k].alpha_geometric()) > std::numbers::pi ? 1 : 0;
      ASSERT_EQ(together.speed()[k], alone[k].speed()) << "element " << k << " step " << j;
      ASSERT_EQ(together.alpha_geometric()[k], alone[k].alpha_geometric()) << k << " " << j;
      ASSERT_EQ(together.alpha_unsteady()[k], alone[k].alpha_unsteady()) << k << " " << j;
      ASSERT_EQ(l.f_c[k], a.f_c) << k << " " << j;
      ASSERT_EQ(l.f_n[k], a.f_n) << k << " " << j;
      ASSERT_EQ(l.m_pitch_axis[k], a.m_pitch_axis) << k << " " << j;
      ASSERT_EQ(l.m_moment_axis[k], a.m_moment_axis) << k << " " << j;
      ASSERT_EQ(l.cl[k], a.cl) << k << " " << j;
      ASSERT_EQ(l.cd[k], a.cd) << k << " " << j;
      ASSERT_EQ(l.cm_pitch_axis[k], a.cm_pitch_axis) << k << " " << j;
      ASSERT_EQ(l.alpha_eff[k], a.alpha_eff) << k << " " << j;
    }
    ASSERT_EQ(out_of_range, outside_alone) << "step " << j;
    outside += out_of_range;
  }
  // The mix did reach the cases it is meant to exercise.
  EXPECT_GT(outside, 0);
  EXPECT_GT(reversed, 0);
  EXPECT_EQ(together.speed()[5], 0.0);
}

// Runs `a` and `b` (same elements) through 300 steps of the mixed kinematics and calls
// check(step) after each step's loads.
template <class Check>
void run_pair(SectionArray& a, SectionArray& b, Check&& check) {
  const std::size_t n = a.size();
  std::vector<double> induced(n);
  const std::vector<double> ones(n, 1.0);
  for (int j = 0; j < 300; ++j) {
    for (SectionArray* s : {&a, &b}) {
      for (std::size_t k = 0; k < n; ++k) {
        const SectionInput e = kinematics(static_cast<int>(k), j, 2e-4);
        s->inputs().w_c[k] = e.w_c;
        s->inputs().w_n[k] = e.w_n;
        s->inputs().w_n_rate[k] = e.w_n_rate;
        s->inputs().alpha_rate[k] = e.alpha_rate;
        s->inputs().alpha_acc[k] = e.alpha_acc;
        induced[k] = 0.01 * std::sin(0.1 * j + static_cast<double>(k));
      }
      if (j == 0) {
        s->start();
      } else {
        s->advance(2e-4);
      }
      s->compute_loads(induced.data(), ones.data());
    }
    check(j);
  }
}

std::vector<double> chords_of(int n) {
  std::vector<double> chords;
  for (int k = 0; k < n; ++k) chords.push_back(0.001 + 0.3 * k / (n - 1));
  return chords;
}

// A Reynolds-number set of two copies of one polar gives that polar's loads bit for bit, in
// loads and in the lifting line's lift curves.
TEST(SectionArray, ReynoldsSetOfOnePolarTwiceEqualsThePolarBitForBit) {
  const std::shared_ptr<const AirfoilPolar> polar =
      io::read_polar(std::string(FLAPIR_SOURCE_DIR) + "/configs/airfoils/naca8306_inviscid.pol");
  const ReynoldsPolarSet set({{1e3, polar}, {1e7, polar}});
  SectionParameters common;
  common.polar = polar.get();
  SectionArray single(chords_of(37), common);
  common.reynolds_set = &set;
  SectionArray with_set(chords_of(37), common);
  std::vector<double> trial(37), cl_a(37), cl_b(37), slope_a(37), slope_b(37);
  run_pair(single, with_set, [&](int j) {
    const SectionLoadArrays &a = single.loads(), &b = with_set.loads();
    for (std::size_t k = 0; k < 37; ++k) {
      ASSERT_EQ(a.f_n[k], b.f_n[k]) << k << " " << j;
      ASSERT_EQ(a.f_c[k], b.f_c[k]) << k << " " << j;
      ASSERT_EQ(a.m_pitch_axis[k], b.m_pitch_axis[k]) << k << " " << j;
      trial[k] = a.alpha_eff[k] + 0.02 * static_cast<double>(k % 5);
    }
    single.lift_all(37, trial.data(), cl_a.data(), slope_a.data());
    with_set.lift_all(37, trial.data(), cl_b.data(), slope_b.data());
    for (std::size_t k = 0; k < 37; ++k) {
      ASSERT_EQ(cl_a[k], cl_b[k]) << k << " " << j;
      ASSERT_EQ(slope_a[k], slope_b[k]) << k << " " << j;
    }
  });
}

// Each element takes the coefficients of its own Reynolds number rho U c / mu this step:
// linear in log Re between the two polars, held at either outside (and counted).
TEST(SectionArray, ReynoldsSetInterpolatesAtEachElementsReynoldsNumber) {
  const std::shared_ptr<const AirfoilPolar> low =
      io::read_polar(std::string(FLAPIR_SOURCE_DIR) + "/configs/airfoils/naca8306_inviscid.pol");
  const auto high = std::make_shared<const AirfoilPolar>(AirfoilPolar::thin_airfoil(30.0));
  const double re_low = 2e3, re_high = 2e4;
  const ReynoldsPolarSet set({{re_low, low}, {re_high, high}});
  SectionParameters common;
  common.polar = low.get();
  common.reynolds_set = &set;
  common.density = 1.1;
  common.viscosity = 1.5e-5;
  SectionArray a(chords_of(37), common), b(chords_of(37), common);
  int inside = 0, outside = 0;
  run_pair(a, b, [&](int j) {
    int counted = 0;
    for (std::size_t k = 0; k < 37; ++k) {
      const double re = 1.1 * a.speed()[k] * chords_of(37)[k] / 1.5e-5;
      EXPECT_NEAR(a.reynolds()[k], re, 1e-9 * re) << k << " " << j;
      const double w = std::clamp(std::log(re / re_low) / std::log(re_high / re_low), 0.0, 1.0);
      const double alpha = a.loads().alpha_eff[k];
      const double cl = (1.0 - w) * low->lookup(alpha).cl + w * high->lookup(alpha).cl;
      const bool in_set = std::abs(alpha) <= 20.0 * std::numbers::pi / 180.0;
      if (in_set) {
        EXPECT_NEAR(a.loads().cl[k], cl, 1e-12) << k << " " << j;
      }
      const bool out = !(re >= re_low && re <= re_high);
      counted += out ? 1 : 0;
      (out ? outside : inside) += 1;
    }
    EXPECT_EQ(a.reynolds_outside(), counted) << j;
  });
  EXPECT_GT(inside, 1000);
  EXPECT_GT(outside, 1000);
}

// start() forgets the previous run entirely, even one that went non-finite: a restarted array
// gives exactly a fresh array's results (Wing::start restarts its elements for each simulation).
TEST(SectionArray, RestartAfterANonFiniteRunEqualsAFreshStart) {
  const AirfoilPolar polar = AirfoilPolar::thin_airfoil(30.0);
  SectionParameters common;
  common.polar = &polar;
  const std::vector<double> chords = {0.05, 0.1, 0.2};
  SectionArray used(chords, common), fresh(chords, common);
  auto fill = [](SectionArray& s, int j, double w_c) {
    for (std::size_t k = 0; k < s.size(); ++k) {
      const SectionInput e = kinematics(static_cast<int>(k) * 4, j, 1e-3);
      s.inputs().w_c[k] = w_c;
      s.inputs().w_n[k] = e.w_n;
      s.inputs().w_n_rate[k] = e.w_n_rate;
      s.inputs().alpha_rate[k] = e.alpha_rate;
      s.inputs().alpha_acc[k] = e.alpha_acc;
    }
  };
  const std::vector<double> induced(chords.size(), 0.0), ones(chords.size(), 1.0);
  fill(used, 0, -3.0);
  used.start();
  for (int j = 1; j < 20; ++j) {
    fill(used, j, j < 10 ? -3.0 : std::nan(""));
    used.advance(1e-3);
  }
  ASSERT_TRUE(std::isnan(used.alpha_geometric()[0]));
  for (int j = 0; j < 50; ++j) {
    for (SectionArray* s : {&used, &fresh}) {
      fill(*s, j, -3.0);
      if (j == 0) {
        s->start();
      } else {
        s->advance(1e-3);
      }
      s->compute_loads(induced.data(), ones.data());
    }
    for (std::size_t k = 0; k < chords.size(); ++k) {
      ASSERT_EQ(used.alpha_geometric()[k], fresh.alpha_geometric()[k]) << k << " " << j;
      ASSERT_EQ(used.loads().f_n[k], fresh.loads().f_n[k]) << k << " " << j;
    }
  }
}

// The effective wind's speed ratio h (the unsteady wake's vector downwash) scales the
// circulatory loads by h^2: two arrays with the same kinematics (no rates, so no apparent
// mass) and induced angles, loads at h = 1 and at a per-element h, differ by h^2 in every
// load, to rounding.
TEST(SectionArray, SpeedRatioScalesTheCirculatoryLoadsByItsSquare) {
  const std::shared_ptr<const AirfoilPolar> polar =
      io::read_polar(std::string(FLAPIR_SOURCE_DIR) + "/configs/airfoils/naca8306_inviscid.pol");
  SectionParameters common;
  common.polar = polar.get();
  const std::vector<double> chords(8, 0.1);
  SectionArray plain(chords, common), scaled(chords, common);
  std::vector<double> induced(chords.size()), ratio(chords.size()), ones(chords.size(), 1.0);
  for (std::size_t k = 0; k < chords.size(); ++k) {
    induced[k] = 0.02 * static_cast<double>(k) - 0.05;
    ratio[k] = 0.8 + 0.05 * static_cast<double>(k);
  }
  for (int j = 0; j < 30; ++j) {
    for (SectionArray* s : {&plain, &scaled}) {
      for (std::size_t k = 0; k < chords.size(); ++k) {
        SectionInput e = kinematics(static_cast<int>(k) + 6, j, 1e-3);  // (element 5 is at rest)
        e.w_n_rate = 0.0;  // no apparent mass: every load is circulatory
        e.alpha_rate = 0.0;
        e.alpha_acc = 0.0;
        s->inputs().w_c[k] = e.w_c;
        s->inputs().w_n[k] = e.w_n;
        s->inputs().w_n_rate[k] = e.w_n_rate;
        s->inputs().alpha_rate[k] = e.alpha_rate;
        s->inputs().alpha_acc[k] = e.alpha_acc;
      }
      if (j == 0) {
        s->start();
      } else {
        s->advance(1e-3);
      }
    }
    plain.compute_loads(induced.data(), ones.data());
    scaled.compute_loads(induced.data(), ratio.data());
    for (std::size_t k = 0; k < chords.size(); ++k) {
      const double h2 = ratio[k] * ratio[k];
      EXPECT_NEAR(scaled.loads().f_n[k], h2 * plain.loads().f_n[k],
                  1e-12 * (1.0 + std::abs(plain.loads().f_n[k])))
          << k;
      EXPECT_NEAR(scaled.loads().f_c[k], h2 * plain.loads().f_c[k],
                  1e-12 * (1.0 + std::abs(plain.loads().f_c[k])))
          << k;
      EXPECT_NEAR(scaled.loads().m_pitch_axis[k], h2 * plain.loads().m_pitch_axis[k],
                  1e-12 * (1.0 + std::abs(plain.loads().m_pitch_axis[k])))
          << k;
      ASSERT_NE(plain.loads().f_n[k], 0.0) << k;
    }
  }
}

}  // namespace
}  // namespace flapir
