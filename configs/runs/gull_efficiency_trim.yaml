# Maximum propulsive efficiency of the Fritz & Long gull-sized wing pair (model.md §5) at
# trim: mean lift at least the weight of a 0.25 kg vehicle (2.45 N) and mean thrust at least
# its estimated drag (0.30 N: body plus the profile drag an inviscid polar omits), in
# level flight at 11 m/s. Schema: configs/README.md ("Run files").
design: ../default_design.yaml
variables:
  - {path: frequency_hz, min: 2.0, max: 10.0}
  - {path: "wings[0].kinematics.flap.amplitude_deg", min: 10, max: 50}
  - {path: "wings[0].kinematics.twist.amplitude_deg", min: 0, max: 45}
  - {path: "wings[0].kinematics.twist.phase_deg", min: 30, max: 150}
  - {path: "wings[0].kinematics.pitch.mean_deg", min: -6, max: 8}
  - {path: "wings[0].kinematics.flap.mean_deg", min: -10, max: 15}    # dihedral offset
objectives:
  - {output: propulsive_efficiency, goal: maximize}
constraints:
  - {output: mean.lift_N, min: 2.45}
  - {output: mean.thrust_N, min: 0.30}
optimizer:
  algorithm: lshade_nlpsr
  max_evaluations: 15050           # 50 members shrinking to 4
  population: 50
  seed: 7
refinement:
  enabled: true
  algorithm: cobyla
  max_evaluations: 400
