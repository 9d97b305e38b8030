# The thrust-versus-power trade-off of the gull-sized wing pair carrying 2.45 N: a
# two-objective DEMO run whose archive is the Pareto front (pareto.csv); best.yaml is the
# compromise point nearest the ideal. Schema: configs/README.md ("Run files").
design: ../default_design.yaml
variables:
  - {path: frequency_hz, min: 2.0, max: 10.0}
  - {path: "wings[0].kinematics.flap.amplitude_deg", min: 10, max: 50}
  - {path: "wings[0].kinematics.twist.amplitude_deg", min: 0, max: 45}
  - {path: "wings[0].kinematics.twist.phase_deg", min: 30, max: 150}
  - {path: "wings[0].kinematics.pitch.mean_deg", min: -6, max: 8}
objectives:
  - {output: mean.thrust_N, goal: maximize}
  - {output: mean.power_W, goal: minimize}
constraints:
  - {output: mean.lift_N, min: 2.45}
optimizer:
  population: 60
  generations: 200
  archive: 100
  seed: 3
  hypervolume_reference: [0.0, 60.0]   # thrust 0 N, power 60 W
