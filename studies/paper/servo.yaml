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
  - {path: winch.torque_max, values: {from: 0.02, to: 1.0, count: 50}}
