# ACTS twin of manipulability.yaml (no winches: the cable lengths are not actuated, so
# J = A^-1 instead of A^-1 [I, -U], docs/model.md §6). 1/w_s against the common inclination.
vacts: 1
name: manipulability_acts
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
  - {path: "cables[*].length", values: [0.5, 1.0, 2.0]}
  - {path: "cables[*].inclination", values: {from: 1, to: 89, step: 1}}
