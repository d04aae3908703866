# A rigid payload with three attachment points and an attitude.
vacts: 1
name: rigid
system:
  quadrotor: {mass: 1.05, arm_length: 0.125, k_f: 3.55e-6, k_m: 5.4e-8, thrust_max: 4.5}
  winch: {mass: 0.15, drum_radius: 0.02, torque_max: 0.5886}
  payload:
    type: rigid
    mass: 1.0
    com: [0, 0, -0.02]
    inertia: [0.01, 0.01, 0.02]
    attachments: [[0.1, 0, 0], [-0.05, 0.0866, 0], [-0.05, -0.0866, 0]]
    position: [0, 0, 1]
    attitude: [10, -5, 30]
  cables:
    - {quadrotor: 0, attachment: 0, azimuth: 0, inclination: 45}
    - {quadrotor: 1, attachment: 1, azimuth: 120, inclination: 45}
    - {quadrotor: 2, attachment: 2, azimuth: -120, inclination: 45}
  required: {moment: [0, 0, 0.1], disturbance: {moment: [0.05, 0.05, 0.05]}, moment_scale: 0.1}
sweep:
  - {path: "payload.attitude[2]", values: [0, 45, 90]}
  - {path: "payload.attachments[0]", values: [[0.1, 0, 0], [0.12, 0, 0]]}
