# Not implemented by the reference (s_j = 2: a tension polygon): vacts_ref.py must refuse it.
vacts: 1
name: ref_unsupported_shared
system:
  quadrotor: {mass: 1.05, arm_length: 0.125, k_f: 3.55e-6, k_m: 5.4e-8, thrust_max: 4.5}
  winch: {mass: 0.15, drum_radius: 0.02, torque_max: 0.5886}
  payload: {type: point, mass: 1.0}
  cables:
    - {quadrotor: 0, azimuth: 0,   inclination: 40}
    - {quadrotor: 0, azimuth: 60,  inclination: 40}
    - {quadrotor: 1, azimuth: 180, inclination: 40}
