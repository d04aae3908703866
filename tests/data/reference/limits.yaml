# Reference study: where the winch torque and where the propellers end T, and infeasible rows of
# both kinds: an empty T (a quadrotor of 1.9 kg + 0.15 kg winch cannot lift itself with 4 x 4.5 N)
# and a flat W_a (all cables vertical at inclination 0). 1.6 kg leaves a narrow T.
# 3 x 3 x 4 x 6 = 216 rows.
vacts: 1
name: ref_limits
system:
  quadrotor: {mass: 1.05, com: [0, 0, -0.02], arm_length: 0.125, k_f: 3.55e-6, k_m: 5.4e-8,
              thrust_max: 4.5}
  winch: {mass: 0.15, drum_radius: 0.02, torque_max: 0.5886, axial_offset: 0.02}
  payload: {type: point, mass: 1.0}
  cables:
    - {quadrotor: 0, azimuth: 0,    inclination: 30}
    - {quadrotor: 1, azimuth: 120,  inclination: 30}
    - {quadrotor: 2, azimuth: -120, inclination: 30}
sweep:
  - {path: quadrotor.mass, values: [1.05, 1.6, 1.9]}
  - {path: payload.mass, values: [0.5, 1.0, 3.0]}
  - {path: winch.torque_max, values: {from: 0.02, to: 0.1, count: 4}}
  - {path: "cables[*].inclination", values: [0, 8, 25, 45, 65, 88]}
