vacts: 1
name: bad
system:
  quadrotor: {mass: 1.05, arm_length: 0.125, k_f: 3.55e-6, k_m: 5.4e-8, thrust_max: 4.5}
  winch: {mass: 0.15, drum_radius: 0.02, torque_max: 0.5886}
  payload: {type: point, mass: 1.0}
  cables:
    - {quadrotor: 0, azimuth: 0, inclination: 50}
    - {quadrotor: 1, azimuth: 120, inclination: 50}
    - {quadrotor: 2, azimuth: -120, inclination: 50}
sweep:
  - {path: "cables[*].length", values: {from: 0.5, to: 2, count: 6000000}}
  - {path: "cables[*].inclination", values: {from: 10, to: 60, count: 6000000}}
