# The winch FlyCrane of flycrane.yaml, swept over the height of all three quadrotors above the
# payload (quadrotors[*].position[2], 0.6 to 1.4 m): every row re-derives the six cables from the
# positions (docs/model.md §10b), at polygon_rays 64: W_a's facets come from the Minkowski-sum
# enumeration of docs/model.md §10a (a fraction of a millisecond per row).
vacts: 1
name: flycrane_height
system:
  quadrotor: {mass: 1.05, com: [0, 0, -0.02], arm_length: 0.125, k_f: 3.55e-6, k_m: 5.4e-8,
              thrust_max: 6.0}
  winch: {mass: 0.15, drum_radius: 0.02, torque_max: 0.5886, axial_offset: 0.0}
  payload:
    type: rigid
    mass: 1.2
    inertia: [0.02, 0.02, 0.04]
    attachments: [[0, 0.3, 0], [-0.2598076211353316, -0.15, 0], [0.2598076211353316, -0.15, 0]]
  quadrotors:
    - {yaw: 150, position: [-0.4763139720814412, 0.275, 1.0]}
    - {yaw: 270, position: [0, -0.55, 1.0]}
    - {yaw: 30, position: [0.4763139720814412, 0.275, 1.0]}
  cables:                       # the first cable of a quadrotor goes to its -y_j side
    - {quadrotor: 0, attachment: 0, mount: {offset: [0, -0.08, -0.04]}}
    - {quadrotor: 0, attachment: 1, mount: {offset: [0, 0.08, -0.04]}}
    - {quadrotor: 1, attachment: 1, mount: {offset: [0, -0.08, -0.04]}}
    - {quadrotor: 1, attachment: 2, mount: {offset: [0, 0.08, -0.04]}}
    - {quadrotor: 2, attachment: 2, mount: {offset: [0, -0.08, -0.04]}}
    - {quadrotor: 2, attachment: 0, mount: {offset: [0, 0.08, -0.04]}}
  required:
    disturbance: {force: [0.5, 0.5, 0.5], moment: [0.05, 0.05, 0.05]}
    moment_scale: 0.3
analysis: {polygon_rays: 64}
sweep:
  - {path: "quadrotors[*].position[2]", values: {from: 0.6, to: 1.4, count: 3}}
