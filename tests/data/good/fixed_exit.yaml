# The prototype: a guide hole fixes the coincident point (docs/model.md §7, the experiment).
vacts: 1
name: fixed_exit
system:
  quadrotor: {mass: 1.05, com: [0, 0, -0.02], arm_length: 0.125, k_f: 3.55e-6, k_m: 5.4e-8, thrust_max: 4.5}
  winch: {mass: 0.15, drum_radius: 0.02, torque_max: 0.5886, exit: fixed, point: [0, 0, -0.064],
          drum_inertia: 1.0e-5, speed_max: 30}
  payload: {mass: 0.67}
  cables:
    - {quadrotor: 0, azimuth: 0, inclination: 50}
    - {quadrotor: 1, azimuth: 120, inclination: 50}
    - {quadrotor: 2, azimuth: -120, inclination: 50}
