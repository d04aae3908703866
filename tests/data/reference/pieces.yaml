# Reference study: tension spaces of two pieces (docs/model.md §5: the longest is reported). Found by a
# random search with the reference: a fixed exit off the axis, f_min = 1.5 N, COM and winch
# above the propeller plane, and the cables below the payload's horizon (inclination > 90 deg),
# so that the propeller bounds are crossed four times along t. Rows 18-22 have a T_0 of two pieces.
# 3 x 13 = 39 rows.
vacts: 1
name: ref_pieces
system:
  quadrotor: {mass: 1.05, com: [-0.0189, -0.0264, 0.0237], arm_length: 0.125, k_f: 3.55e-6,
              k_m: 5.4e-8, thrust_min: 1.5, thrust_max: 4.5}
  winch:
    mass: 0.15
    drum_radius: 0.0149
    torque_max: 0.29
    exit: fixed
    point: [-0.0145, -0.0354, -0.0373]
    mount: {offset: [-0.0189, -0.0264, 0.0237], rot_z: 94.4}
  payload: {type: point, mass: 0.5}
  quadrotors: [{yaw: 3}, {yaw: 3}, {yaw: 3}]
  cables:
    - {quadrotor: 0, azimuth: 111.8, inclination: 106}
    - {quadrotor: 1, azimuth: -10,   inclination: 106}
    - {quadrotor: 2, azimuth: -130,  inclination: 106}
sweep:
  - {path: quadrotor.thrust_min, values: [1.0, 1.5, 2.0]}
  - {path: "cables[*].inclination", values: {from: 96, to: 120, step: 2}}
