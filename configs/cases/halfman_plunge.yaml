# Halfman's plunging wing (model.md §5): chord 29.5 cm, NACA 0012 (XFOIL, Re = 886,000),
# 42.5 m/s, plunge amplitude 1 in, k = 0.1. The plunge is the body's heave (the thesis modelled
# it by one blade element of a long flapping wing, beta_0 = h_0 / r). One 2-D strip
# (finite_span: none). Units SI, degrees.
flight:
  speed: 42.5
  density: 1.225
frequency_hz: 4.5857
body_motion:
  heave: {amplitude_m: 0.0254}   # h_0 = 1 in, up positive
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
      span: 1.0
      root_chord: 0.295
      pitch_axis: 0.37
      moment_axis: 0.37
