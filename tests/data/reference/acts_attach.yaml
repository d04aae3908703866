# Reference study: an ACTS (no winch) with cable attachment points below the quadrotor centre, one
# quadrotor with its own attach; the COM and the attachment swept, including attach = COM = 0 where
# the cable makes no moment and t_max is the thrust bound 4 f_max. Cable lengths change only the
# manipulability. 3 x 3 x 2 x 8 = 144 rows.
vacts: 1
name: ref_acts_attach
system:
  quadrotor: {mass: 1.2, com: [0, 0, -0.02], arm_length: 0.125, k_f: 3.55e-6, k_m: 5.4e-8,
              thrust_max: 4.5}
  attach: [0, 0, -0.05]
  payload: {type: point, mass: 1.0}
  quadrotors: [{}, {attach: [0.02, 0, -0.03]}, {}]
  cables:
    - {quadrotor: 0, azimuth: 10,   inclination: 40, length: 1.0}
    - {quadrotor: 1, azimuth: 130,  inclination: 40, length: 1.5}
    - {quadrotor: 2, azimuth: -110, inclination: 40, length: 0.7}
sweep:
  - {path: attach, values: [[0, 0, 0], [0, 0, -0.05], [0.03, -0.01, -0.02]]}
  - {path: quadrotor.com, values: [[0, 0, 0], [0, 0, -0.02], [0.005, 0.005, -0.01]]}
  - {path: "cables[*].length", values: [0.5, 2.0]}
  - {path: "cables[*].inclination", values: {from: 5, to: 75, step: 10}}
