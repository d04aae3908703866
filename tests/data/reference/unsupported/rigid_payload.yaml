# Not implemented by the reference (6-D wrench space): vacts_ref.py must refuse it.
vacts: 1
name: ref_unsupported_rigid
system:
  quadrotor: {mass: 1.05, arm_length: 0.125, k_f: 3.55e-6, k_m: 5.4e-8, thrust_max: 4.5}
  payload:
    type: rigid
    mass: 1.0
    inertia: [0.01, 0.01, 0.02]
    attachments: [[0.1, 0, 0], [-0.05, 0.0866, 0], [-0.05, -0.0866, 0]]
  cables:
    - {quadrotor: 0, attachment: 0, azimuth: 0,    inclination: 40}
    - {quadrotor: 1, attachment: 1, azimuth: 120,  inclination: 40}
    - {quadrotor: 2, attachment: 2, azimuth: -120, inclination: 40}
