// Helpers shared by the test executables: a scratch directory per test and analytic 2-D
// kinematics (designs and harmonic extraction: fixtures.hpp).
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <filesystem>
#include <numbers>
#include <string>
#include <vector>

#include "fixtures.hpp"
#include "flapir/physics/unsteady_section.hpp"

namespace flapir::test {

// The running test's own scratch directory (tests may run in parallel under ctest -j):
// emptied on the first call in each test, the same path on later calls.
inline std::filesystem::path scratch_directory() {
  const ::testing::TestInfo* t = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::string name = "flapir_" + std::string(t->test_suite_name()) + "_" + t->name();
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / name;
  static std::string owner;
  if (owner != name) {
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    owner = name;
  }
  return dir;
}

// Section input of a 2-D airfoil in a uniform stream U (air moving toward -x), pitching by
// theta(t) (nose-up, rad) and plunging by h(t) (positive down, m), exact geometry:
// chord axis (cos th, sin th), upper normal (-sin th, cos th) in (x forward, z up);
// airfoil velocity (0, -hdot); relative air velocity W = (-U, hdot).
inline SectionInput section_input_2d(double u, double th, double thd, double thdd, double hd,
                                     double hdd) {
  const double c = std::cos(th), s = std::sin(th);
  SectionInput in;
  in.w_c = -u * c + hd * s;
  in.w_n = u * s + hd * c;
  // d/dt of W . e_n with e_n' = thd * (-cos th, -sin th): W' = (0, hdd).
  in.w_n_rate = hdd * c + thd * (u * c - hd * s);
  in.alpha_rate = thd;
  in.alpha_acc = thdd;
  return in;
}

// Vertical (perpendicular to the stream, up) component of a section force.
inline double vertical_force(const SectionLoads& l, double th) {
  return l.f_c * std::sin(th) + l.f_n * std::cos(th);
}
// Streamwise component along the flight direction (+x): thrust.
inline double streamwise_force(const SectionLoads& l, double th) {
  return l.f_c * std::cos(th) - l.f_n * std::sin(th);
}

}  // namespace flapir::test
