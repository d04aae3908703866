vacts: 1
name: bad
system:
  quadrotor: {mass: 1.05, arm_length: 0.125, k_f: 3.55e-6, k_m: 5.4e-8, thrust_max: 6.0}
  payload: {type: rigid, mass: 1.2, attachments: [[0, 0.3, 0], [-0.26, -0.15, 0], [0.26, -0.15, 0]]}
  quadrotors: [{position: [-0.48, 0.28, 1]}, {position: [0, -0.55, 1]}, {position: [0.48, 0.28, 1]}]
  cables:
    - {quadrotor: 0, attachment: 0}
    - {quadrotor: 0, attachment: 1}
    - {quadrotor: 1, attachment: 1}
    - {quadrotor: 1, attachment: 2}
    - {quadrotor: 2, attachment: 2}
    - {quadrotor: 2, attachment: 0}
analysis: {continuation: yes please}
