# The FlyCrane of good/flycrane_angles.yaml with every inclination 40 deg: the cables no longer meet.
vacts: 1
name: bad
system:
  quadrotor: {mass: 1.05, arm_length: 0.125, k_f: 3.55e-6, k_m: 5.4e-8, thrust_max: 6.0}
  payload: {type: rigid, mass: 1.2, attachments: [[0, 0.3, 0], [-0.26, -0.15, 0], [0.26, -0.15, 0]]}
  cables:
    - {quadrotor: 0, attachment: 0, azimuth: -177.6140559696, inclination: 40.0000000000, length: 1.1094142599}
    - {quadrotor: 0, attachment: 1, azimuth: 117.0955524938, inclination: 40.0000000000, length: 1.1105404090}
    - {quadrotor: 1, attachment: 1, azimuth: -56.9761324442, inclination: 40.0000000000, length: 1.1079711188}
    - {quadrotor: 1, attachment: 2, azimuth: -123.0238675558, inclination: 40.0000000000, length: 1.1079711188}
    - {quadrotor: 2, attachment: 2, azimuth: 62.9044475062, inclination: 40.0000000000, length: 1.1105404090}
    - {quadrotor: 2, attachment: 0, azimuth: -2.3859440304, inclination: 40.0000000000, length: 1.1094142599}
