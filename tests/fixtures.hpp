// Designs and signal analysis shared by the tests and the validation gallery (no GoogleTest, so
// that the gallery's generator can use them too).
#pragma once

#include <complex>
#include <memory>
#include <numbers>
#include <vector>

#include "flapir/io/polar_reader.hpp"
#include "flapir/physics/design.hpp"

namespace flapir::test {

// A rectangular wing of span R and chord c in a stream V on the thin-airfoil polar, flapping
// frequency 4 Hz, default simulation settings; no motion unless set by the caller.
inline Design rectangular_design(double v, double span, double chord) {
  Design d;
  d.flight.speed = v;
  d.flight.density = 1.225;
  d.frequency_hz = 4.0;
  WingDesign w;
  w.name = "wing";
  w.geometry.span = span;
  w.geometry.root_chord = chord;
  w.airfoil = std::make_shared<const AirfoilPolar>(AirfoilPolar::thin_airfoil(30.0));
  d.wings.push_back(w);
  return d;
}

// rectangular_design(8, 0.3, 0.05) at 6 Hz with its wing's root off the origin at
// (0.02, 0.03, -0.01) m, flapping 25 deg and sweeping 15 deg (60 deg ahead), pitched 6 deg and
// twisted -4 deg: the power bookkeeping's wing (every term of the element sum nonzero).
inline Design offset_flap_sweep_design() {
  Design d = rectangular_design(8.0, 0.3, 0.05);
  d.frequency_hz = 6.0;
  WingDesign& w = d.wings[0];
  w.geometry.root_x = 0.02;
  w.geometry.root_y = 0.03;
  w.geometry.root_z = -0.01;
  w.kinematics.flap.harmonics = {{25.0, 0.0, 1.0}};
  w.kinematics.sweep.harmonics = {{15.0, 60.0, 1.0}};
  w.kinematics.pitch.mean_deg = 6.0;
  w.kinematics.twist.mean_deg = -4.0;
  return d;
}

// `d` with its first wing on XFOIL's NACA 8306 Reynolds-number set (Re 30k, 60k, 100k, 200k;
// configs/airfoils/), with dynamic stall on every polar when the wing has dynamic stall.
inline Design on_naca8306_reynolds_set(Design d) {
  const std::string airfoils = std::string(FLAPIR_SOURCE_DIR) + "/configs/airfoils/naca8306_re";
  std::vector<ReynoldsPolar> members;
  for (const int re : {30, 60, 100, 200})
    members.push_back({re * 1e3, io::read_polar(airfoils + std::to_string(re) + "k.pol")});
  WingDesign& w = d.wings[0];
  w.reynolds_set = std::make_shared<const ReynoldsPolarSet>(members);
  w.airfoil = members.front().polar;
  if (w.dynamic_stall) {
    w.dynamic_stall_set =
        std::make_shared<const LeishmanBeddoesSet>(w.reynolds_set, std::vector<ParameterOverride>{});
    w.dynamic_stall = w.dynamic_stall_set->member(0);
  }
  return d;
}

// Complex amplitude A of the first harmonic of samples x_k = Re(A e^{i 2 pi k / n}) over one
// period of n samples.
inline std::complex<double> first_harmonic(const std::vector<double>& x) {
  const std::size_t n = x.size();
  std::complex<double> sum = 0.0;
  for (std::size_t k = 0; k < n; ++k)
    sum += x[k] * std::exp(std::complex<double>(
        0.0, -2.0 * std::numbers::pi * static_cast<double>(k) / static_cast<double>(n)));
  return 2.0 * sum / static_cast<double>(n);
}

}  // namespace flapir::test
