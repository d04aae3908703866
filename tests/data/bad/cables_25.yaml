vacts: 1
name: bad
system:
  quadrotor: {mass: 1.05, arm_length: 0.125, k_f: 3.55e-6, k_m: 5.4e-8, thrust_max: 4.5}
  winch: {mass: 0.15, drum_radius: 0.02, torque_max: 0.5886}
  payload: {mass: 1.0}
  cables:
    - {quadrotor: 0, azimuth: 0, inclination: 50}
    - {quadrotor: 0, azimuth: 14, inclination: 50}
    - {quadrotor: 1, azimuth: 28, inclination: 50}
    - {quadrotor: 1, azimuth: 42, inclination: 50}
    - {quadrotor: 2, azimuth: 56, inclination: 50}
    - {quadrotor: 2, azimuth: 70, inclination: 50}
    - {quadrotor: 3, azimuth: 84, inclination: 50}
    - {quadrotor: 3, azimuth: 98, inclination: 50}
    - {quadrotor: 4, azimuth: 112, inclination: 50}
    - {quadrotor: 4, azimuth: 126, inclination: 50}
    - {quadrotor: 5, azimuth: 140, inclination: 50}
    - {quadrotor: 5, azimuth: 154, inclination: 50}
    - {quadrotor: 6, azimuth: 168, inclination: 50}
    - {quadrotor: 6, azimuth: 182, inclination: 50}
    - {quadrotor: 7, azimuth: 196, inclination: 50}
    - {quadrotor: 7, azimuth: 210, inclination: 50}
    - {quadrotor: 8, azimuth: 224, inclination: 50}
    - {quadrotor: 8, azimuth: 238, inclination: 50}
    - {quadrotor: 9, azimuth: 252, inclination: 50}
    - {quadrotor: 9, azimuth: 266, inclination: 50}
    - {quadrotor: 10, azimuth: 280, inclination: 50}
    - {quadrotor: 10, azimuth: 294, inclination: 50}
    - {quadrotor: 11, azimuth: 308, inclination: 50}
    - {quadrotor: 11, azimuth: 322, inclination: 50}
    - {quadrotor: 12, azimuth: 336, inclination: 50}
