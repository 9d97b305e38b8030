# FlapIR default optimisation run (the README main job, about a minute on 2 cores):
# the most thrust the Fritz & Long gull-sized wing pair of default_design.yaml can make while
# carrying a 0.25 kg vehicle (2.45 N) within a 35 W peak aerodynamic power.
# Schema: configs/README.md ("Run files"). Outputs: flapir optimize writes the run directory.
design: default_design.yaml        # base design; the variables below override its fields
variables:                         # each a path into the design file, with bounds
  - {path: frequency_hz, min: 3.0, max: 10.0}                               # Hz
  - {path: "wings[0].kinematics.flap.amplitude_deg", min: 10, max: 45}       # deg
  - {path: "wings[0].kinematics.twist.amplitude_deg", min: 0, max: 40}       # tip twist, deg
  - {path: "wings[0].kinematics.twist.phase_deg", min: 30, max: 150}         # lead over flap, deg
  - {path: "wings[0].kinematics.pitch.mean_deg", min: -6, max: 8}            # base pitch, deg
objectives:
  - {output: mean.thrust_N, goal: maximize}
constraints:
  - {output: mean.lift_N, min: 2.45}            # weight of 0.25 kg
  - {output: extremes.power_max_W, max: 35.0}   # motor limit
optimizer:
  algorithm: lshade_nlpsr          # lshade_nlpsr | lshade | jso | classic (configs/README.md,
                                   # "Run files")
  max_evaluations: 10050           # the budget L-SHADE-NLPSR's population (45 members, from
                                   # 10,050 / 223) shrinks over to 4; about a minute
  seed: 1
refinement:                        # NLopt polish of the best design (COBYLA: constrained)
  enabled: true
  max_evaluations: 300
evaluation:
  threads: 0                       # 0: all cores
  max_out_of_polar_fraction: 0.05  # more element-steps outside the polar: failed design
