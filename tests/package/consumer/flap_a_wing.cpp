// FlapIR's solver core on a design built in code: prints the mean lift and thrust.
#include <cmath>
#include <cstdio>
#include <memory>

#include "flapir/physics/airfoil_polar.hpp"
#include "flapir/physics/flapping_mav.hpp"

int main() {
  flapir::Design design;
  design.flight.speed = 10.0;
  design.flight.density = 1.225;
  design.frequency_hz = 6.0;
  flapir::WingDesign wing;
  wing.geometry.span = 0.4;
  wing.geometry.root_chord = 0.08;
  wing.airfoil = std::make_shared<const flapir::AirfoilPolar>(flapir::AirfoilPolar::thin_airfoil());
  wing.kinematics.flap.harmonics = {{30.0, 0.0, 1.0}};  // 30 deg sinusoid
  wing.kinematics.pitch.mean_deg = 4.0;
  design.wings.push_back(wing);
  flapir::FlappingMAV mav(design);
  const flapir::Summary s = mav.simulate();
  std::printf("mean lift %.6f N, thrust %.6f N\n", s.mean.lift, s.mean.thrust);
  return s.finite && s.mean.lift > 0.0 && s.mean.thrust > 0.0 ? 0 : 1;
}
