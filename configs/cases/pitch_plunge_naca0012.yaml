# A heaving and pitching NACA 0012 strip, the classic flapping-foil propulsor (the conditions of
# Anderson, Streitlien, Barrett & Triantafyllou, "Oscillating foils of high propulsive
# efficiency", J. Fluid Mech. 360, 1998: heave amplitude 0.75 chord, pivot at one third of the
# chord, pitch leading the heave velocity by 90 deg, Strouhal number 2 f h0 / V = 0.3), in air
# at Re about 41,000. The whole motion is the body's (body_motion): the strip is a wing without
# kinematics of its own, its pitch axis on the body origin. XFOIL's NACA 0012 Reynolds-number set
# with dynamic stall; one 2-D strip (finite_span: none). Illustrates body motion and polar sets;
# the paper's figures are not shipped, so this is not a validation. Units SI, degrees.
flight:
  speed: 6.0
  density: 1.225
frequency_hz: 12.0            # St = 2 f h0 / V = 0.3
body_motion:
  heave: {amplitude_m: 0.075} # h0 = 0.75 c, up positive
  pitch: {amplitude_deg: 30, phase_deg: 90}    # nose up while rising fastest
simulation:
  steps_per_cycle: 200
  cycles: 6
  cycles_averaged: 1
  elements: 1
  finite_span: none
wings:
  - name: foil
    airfoil:
      - ../airfoils/naca0012_re30k.pol
      - ../airfoils/naca0012_re60k.pol
      - ../airfoils/naca0012_re100k.pol
      - ../airfoils/naca0012_re200k.pol
      - ../airfoils/naca0012_re300k.pol
      - ../airfoils/naca0012_re500k.pol
    geometry:
      span: 1.0
      root_chord: 0.1
      pitch_axis: 0.3333      # the body origin, about which the body pitches
      moment_axis: 0.3333
