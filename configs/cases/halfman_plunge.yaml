# Halfman's plunging wing (model.md §5): chord 29.5 cm, NACA 0012 (XFOIL, Re = 886,000),
# 42.5 m/s, plunge amplitude 1 in, k = 0.1. Plunge is modelled as the thesis does: one blade
# element of a long flapping wing, beta_0 = h_0 / r (r = 25 m, beta_0 = 0.0582 deg).
# 2-D strips (finite_span: none). Units SI, degrees.
flight:
  speed: 42.5
  density: 1.225
frequency_hz: 4.5857
simulation:
  steps_per_cycle: 128
  cycles: 6
  cycles_averaged: 1
  elements: 1
  finite_span: none
wings:
  - name: model
    airfoil: ../airfoils/naca0012_re886k.pol
    geometry:
      span: 50.0           # the single element sits at r = 25 m
      root_chord: 0.295
      pitch_axis: 0.37
      moment_axis: 0.37
    kinematics:
      flap: {amplitude_deg: 0.058211}   # h_0 = 0.0254 m at r = 25 m
