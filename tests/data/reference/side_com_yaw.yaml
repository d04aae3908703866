# Reference study: cable leaving the drum on side -1 and +1, a quadrotor COM off its axis, a winch
# COM off the drum axis, and a different yaw on every quadrotor (one of them swept).
# 2 x 5 x 3 x 4 = 120 rows.
vacts: 1
name: ref_side_com_yaw
system:
  quadrotor: {mass: 1.05, com: [0.012, -0.006, -0.02], arm_length: 0.125, k_f: 3.55e-6,
              k_m: 5.4e-8, thrust_max: 4.5}
  winch:
    mass: 0.15
    drum_radius: 0.02
    com: [0, 0.005, -0.01]
    torque_max: 0.5886
    axial_offset: 0.015
    side: -1
    mount: {offset: [0.01, 0, -0.03], rot_z: 30}
  payload: {type: point, mass: 0.9}
  quadrotors: [{yaw: 30}, {yaw: -45}, {yaw: 120, quadrotor: {com: [-0.01, 0.004, -0.025]}}]
  cables:
    - {quadrotor: 0, azimuth: 0,    inclination: 40}
    - {quadrotor: 1, azimuth: 120,  inclination: 40}
    - {quadrotor: 2, azimuth: -120, inclination: 40}
sweep:
  - {path: winch.side, values: [-1, 1]}
  - {path: "quadrotors[1].yaw", values: {from: -90, to: 90, count: 5}}
  - {path: quadrotor.com, values: [[0.012, -0.006, -0.02], [0, 0, 0], [-0.02, 0.01, 0.01]]}
  - {path: "cables[*].inclination", values: [10, 25, 40, 60]}
