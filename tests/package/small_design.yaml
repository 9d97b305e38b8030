# A cheap design for the installation test (tests/package/check_install.cmake).
flight: {speed: 11.0, density: 1.225}
frequency_hz: 6.0
simulation: {steps_per_cycle: 24, cycles: 2, elements: 6}
wings:
  - name: wing
    airfoil: thin_airfoil
    dynamic_stall: none
    geometry: {span: 0.445, root_chord: 0.076}
    kinematics:
      flap: {amplitude_deg: 30}
      pitch: {mean_deg: -3}
      twist: {amplitude_deg: 20, phase_deg: 90}
