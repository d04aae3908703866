# Case-study conclusion (iv): "the stall torque of the servo motor should be large enough". The
# winch stall torque tau_max is swept; plot_servo.py finds, for every drum radius and inclination,
# the smallest tau_max at which no cable is bounded by its winch (limit_<i> != winch_torque), i.e.
# the servo no longer costs capacity margin, and compares it with the 6 kg.cm (0.5886 N m) servo.
vacts: 1
name: servo
system:
  gravity: 9.81
  quadrotor: {mass: 1.05, com: [0, 0, -0.02], arm_length: 0.125, k_f: 3.55e-6, k_m: 5.4e-8,
              thrust_min: 0.0, thrust_max: 4.5, inertia: [0.0123, 0.0123, 0.0224]}
  winch:
    mass: 0.15
    drum_radius: 0.02
    com: [0, 0, 0]
    torque_max: 0.5886
    axial_offset: 0.02
    exit: tangent
    side: 1
    mount: {offset: [0, 0, 0], rot_z: 0}
  payload: {type: point, mass: 1.0}
  cables:
    - {quadrotor: 0, azimuth: 0,    inclination: 50, length: 1.0}
    - {quadrotor: 1, azimuth: 120,  inclination: 50, length: 1.0}
    - {quadrotor: 2, azimuth: -120, inclination: 50, length: 1.0}
sweep:
  - {path: winch.drum_radius, values: [0.01, 0.015, 0.02, 0.03]}
  - {path: "cables[*].inclination", values: {from: 0, to: 80, step: 5}}
  # 5 mN m steps up to 0.2 N m (the quasi-static need is of the order t_max r_d), then coarser
  # up to 1 N m, with the paper's 6 kg.cm = 0.5886 N m itself.
  - path: winch.torque_max
    values: [0.005, 0.01, 0.015, 0.02, 0.025, 0.03, 0.035, 0.04, 0.045, 0.05, 0.055, 0.06, 0.065, 0.07, 0.075, 0.08, 0.085, 0.09, 0.095, 0.1, 0.105, 0.11, 0.115, 0.12, 0.125, 0.13, 0.135, 0.14, 0.145, 0.15, 0.155, 0.16, 0.165, 0.17, 0.175, 0.18, 0.185, 0.19, 0.195, 0.2, 0.25, 0.3, 0.4, 0.5, 0.5886, 0.7, 1]
