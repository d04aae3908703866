# s_j = 2: quadrotor 0 carries cables 0 and 1, each with its own winch mount. Their drums are 0.1 m
# apart and so are their cable ends (same direction, lengths 1 and 1.1): the pair closes
# (docs/model.md §10b).
vacts: 1
name: two_cables
system:
  quadrotor: {mass: 1.05, arm_length: 0.125, k_f: 3.55e-6, k_m: 5.4e-8, thrust_max: 4.5}
  winch: {mass: 0.15, drum_radius: 0.02, torque_max: 0.5886, mount: {offset: [0, 0, -0.05]}}
  payload: {mass: 1.0}
  cables:
    - {quadrotor: 0, azimuth: 0, inclination: 50, mount: {offset: [0.05, 0, -0.05]}}
    - {quadrotor: 0, azimuth: 0, inclination: 50, length: 1.1, mount: {offset: [-0.05, 0, -0.05], rot_z: 180}}
    - {quadrotor: 1, azimuth: 180, inclination: 50}
