# ACTS twin of inclination.yaml: the same quadrotors, payload and cables, without winches (the
# cables are tied at the quadrotor centre J, attach [0, 0, 0]; m_j = m_q). Capacity margin against
# the common inclination; the paper reports its optimum near 50 deg (comparison (ii)).
vacts: 1
name: inclination_acts
system:
  gravity: 9.81
  quadrotor: {mass: 1.05, com: [0, 0, -0.02], arm_length: 0.125, k_f: 3.55e-6, k_m: 5.4e-8,
              thrust_min: 0.0, thrust_max: 4.5, inertia: [0.0123, 0.0123, 0.0224]}
  attach: [0, 0, 0]
  payload: {type: point, mass: 1.0}
  cables:
    - {quadrotor: 0, azimuth: 0,    inclination: 50, length: 1.0}
    - {quadrotor: 1, azimuth: 120,  inclination: 50, length: 1.0}
    - {quadrotor: 2, azimuth: -120, inclination: 50, length: 1.0}
sweep:
  - {path: "cables[*].inclination", values: {from: 0, to: 80, step: 1}}
