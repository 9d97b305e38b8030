# A short run for the installation test: maximise thrust at 2 N of lift.
design: small_design.yaml
variables:
  - {path: frequency_hz, min: 3.0, max: 10.0}
  - {path: "wings[0].kinematics.flap.amplitude_deg", min: 10, max: 45}
objectives:
  - {output: mean.thrust_N, goal: maximize}
constraints:
  - {output: mean.lift_N, min: 2.0}
optimizer: {algorithm: classic, population: 8, generations: 3, seed: 2}
refinement: {max_evaluations: 10}
