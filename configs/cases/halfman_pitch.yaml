# Halfman's pitching wing (model.md §5; thesis Figs. 5.2-5.9): chord 29.5 cm, NACA 0012 (XFOIL,
# Re = 886,000), 42.5 m/s, pitch axis at 37 % chord, amplitude 6.74 deg, k = omega b / V = 0.1.
# Compared with 2-D theory, so the strips are 2-D (finite_span: none). Units SI, degrees.
flight:
  speed: 42.5
  density: 1.225
frequency_hz: 4.5857       # omega = k V / b = 28.81 rad/s
simulation:
  steps_per_cycle: 128
  cycles: 6
  cycles_averaged: 1
  elements: 4
  finite_span: none
wings:
  - name: model
    airfoil: ../airfoils/naca0012_re886k.pol
    geometry:
      span: 0.609
      root_chord: 0.295
      pitch_axis: 0.37
      moment_axis: 0.37    # moments reported about the pitch axis, as measured
    kinematics:
      pitch: {amplitude_deg: 6.74}
