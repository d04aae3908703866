# What the paper builds next: a rigid payload. Six quadrotors with embedded winches (the
# experiment's quadrotor, winch and guide hole) carry a 2 kg platform, 0.3 m in radius, by one
# cable each. Attachment k sits at 60 k deg on the rim; its cable leaves at 60 k deg +/- 15 deg
# (alternately), so that the cables also hold yaw (radial cables would give W rank 5). The
# platform takes off, hovers, turns 15 deg in yaw, hovers, and is resized at a fixed pose: the
# cables lengthen from 1.0 m to 1.3 m while their inclination drops from 40 deg to 30 deg (the
# quadrotors climb by 0.36 m at about the same horizontal reach), then it hovers again. docs/simulation.md discusses
# the run; scripts/reproduce.sh draws it.
#   vacts simulate studies/paper/rigid_platform.yaml --out out/rigid_platform
vacts: 1
name: rigid_platform
system:
  gravity: 9.81
  quadrotor: {mass: 1.05, com: [0, 0, -0.02], arm_length: 0.125, k_f: 3.55e-6, k_m: 5.4e-8,
              thrust_min: 0.0, thrust_max: 4.5, inertia: [0.0123, 0.0123, 0.0224]}
  winch:
    mass: 0.15
    drum_radius: 0.02
    com: [0, 0, 0]
    torque_max: 0.5886
    exit: fixed
    point: [0, 0, -0.064]
    drum_inertia: 5.0e-3
    speed_max: 6.5
  payload:
    type: rigid
    mass: 2.0
    com: [0, 0, 0]
    inertia: [0.045, 0.045, 0.09]     # a 0.3 m disc: m r^2 / 4, m r^2 / 2
    attachments: [[0.3, 0, 0], [0.15, 0.2598, 0], [-0.15, 0.2598, 0],
                  [-0.3, 0, 0], [-0.15, -0.2598, 0], [0.15, -0.2598, 0]]
  cables:
    - {quadrotor: 0, attachment: 0, azimuth: 15,   inclination: 40, length: 1.0}
    - {quadrotor: 1, attachment: 1, azimuth: 45,   inclination: 40, length: 1.0}
    - {quadrotor: 2, attachment: 2, azimuth: 135,  inclination: 40, length: 1.0}
    - {quadrotor: 3, attachment: 3, azimuth: 165,  inclination: 40, length: 1.0}
    - {quadrotor: 4, attachment: 4, azimuth: -105,  inclination: 40, length: 1.0}
    - {quadrotor: 5, attachment: 5, azimuth: -75,  inclination: 40, length: 1.0}
simulate:
  integrator: rk4
  step: 0.001
  rates: {main: 50, attitude: 200}
  control: {cutoff: 2.0, damping: 1.0, winch_gain: 2.0, speed_fraction: 0.7,
            attitude_cutoff: 25.0, attitude_damping: 1.0, moment_feedforward: true,
            tension_min: 1.0}
  plant: {cable_stiffness: 2.0e4, cable_damping: 20.0, servo_gain: 0.5}
  output: {every: 10}
  start: [0, 0, 0]
  waypoints:
    - {time: 6,  payload: [0, 0, 1.0]}                 # take-off
    - {time: 8}                                        # hover
    - {time: 13, attitude: [0, 0, 15]}                 # yaw turn
    - {time: 15}                                       # hover
    - {time: 25, lengths: [1.3, 1.3, 1.3, 1.3, 1.3, 1.3],
                 inclination: [30, 30, 30, 30, 30, 30]}  # resize at a fixed pose
    - {time: 28}                                       # hover
