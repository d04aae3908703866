# The FlyCrane of flycrane_acts.yaml with winches (a VACTS): each quadrotor carries two winches
# (0.15 kg, drum radius 2 cm, 6 kg.cm stall torque, tangent exit), one per cable, mounted 8 cm
# either side of its centre along y_j and 4 cm below; each quadrotor's yaw turns x_j outwards, so
# its two drums sit towards its two attachment points. Placed by `position` (docs/model.md §10b):
# each tangent exit point depends on the cable direction, and vacts solves that small fixed point
# at the level attitude RotZ(yaw).
vacts: 1
name: flycrane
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
