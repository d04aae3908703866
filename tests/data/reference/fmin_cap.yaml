# Reference study: a minimum propeller thrust f_min > 0 (P shrinks from below), cable tension caps
# (the `cap` limit) and minimum tensions, and an override of one quadrotor's thrust_max below some
# swept thrust_min values (those rows are `error` rows: thrust_min > thrust_max).
# 4 x 2 x 3 x 2 x 4 = 192 rows.
vacts: 1
name: ref_fmin_cap
system:
  quadrotor: {mass: 1.05, com: [0, 0, -0.02], arm_length: 0.125, k_f: 3.55e-6, k_m: 5.4e-8,
              thrust_max: 4.5}
  winch: {mass: 0.15, drum_radius: 0.015, torque_max: 0.5886, axial_offset: 0.02}
  payload: {type: point, mass: 1.0}
  quadrotors: [{}, {}, {quadrotor: {thrust_max: 4.2}}]
  cables:
    - {quadrotor: 0, azimuth: 0,    inclination: 30, tension_max: 3.5}
    - {quadrotor: 1, azimuth: 120,  inclination: 30}
    - {quadrotor: 2, azimuth: -120, inclination: 30}
sweep:
  - {path: quadrotor.thrust_min, values: [0, 0.5, 1.5, 2.6]}
  - {path: "quadrotors[2].quadrotor.thrust_max", values: [4.2, 2.5]}
  - {path: "cables[1].tension_max", values: [1.5, 3.0, 50]}
  - {path: "cables[*].tension_min", values: [0, 0.8]}
  - {path: "cables[*].inclination", values: [5, 20, 35, 50]}
