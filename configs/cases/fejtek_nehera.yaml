# Fejtek & Nehera's rigid flapping wing (model.md §5; thesis Figs. 5.11-5.18): chord 76 mm,
# span 305 mm, NACA 8318 (XFOIL, Re = 107,000, trips at 10 % chord), f = 3.3 Hz,
# beta_0 = 45 deg, V = 21.4 m/s (advance ratio lambda = 4.3), flapping axis angle delta = 0
# (the thesis also runs 15 and 30 deg: change flight.axis_angle_deg). Units SI, degrees.
flight:
  speed: 21.4
  density: 1.225
  axis_angle_deg: 0
frequency_hz: 3.3
simulation:
  steps_per_cycle: 120
  cycles: 3
  cycles_averaged: 1
  elements: 30
  finite_span: mirror
wings:
  - name: wing
    airfoil: ../airfoils/naca8318_re107k.pol
    geometry:
      span: 0.305
      root_chord: 0.076
      pitch_axis: 0.25
    kinematics:
      flap: {amplitude_deg: 45}
