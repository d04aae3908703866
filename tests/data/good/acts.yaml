# An ACTS (no winch): three fixed-length cables attached 5 cm under each quadrotor.
vacts: 1
name: acts
system:
  quadrotor: {mass: 1.05, com: [0, 0, -0.02], arm_length: 0.125, k_f: 3.55e-6, k_m: 5.4e-8, thrust_max: 4.5}
  attach: [0, 0, -0.05]
  payload: {mass: 1.0}
  cables:
    - {quadrotor: 0, azimuth: 0, inclination: 50}
    - {quadrotor: 1, azimuth: 120, inclination: 50}
    - {quadrotor: 2, azimuth: -120, inclination: 50}
