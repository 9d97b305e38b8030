// The vectorised blade-element loops: every element of a SectionArray gets exactly (bit for
// bit) the result of the same element advanced alone, over a mix of conditions that exercises
// every select of the loops: a real XFOIL polar entered and left at both ends, reversed flow
// (the angle unwrapped across +-pi), an element at rest (speed below kSpeedFloor), chords from
// 1 mm to 0.3 m. 37 elements: full vectors and a remainder.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "flapir/io/polar_reader.hpp"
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
    const int out_of_range = together.compute_loads(induced.data());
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
  const std::vector<double> induced(chords.size(), 0.0);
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
      s->compute_loads(induced.data());
    }
    for (std::size_t k = 0; k < chords.size(); ++k) {
      ASSERT_EQ(used.alpha_geometric()[k], fresh.alpha_geometric()[k]) << k << " " << j;
      ASSERT_EQ(used.loads().f_n[k], fresh.loads().f_n[k]) << k << " " << j;
    }
  }
}

}  // namespace
}  // namespace flapir
