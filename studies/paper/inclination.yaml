# Case-study conclusion (iii) and comparison (i): capacity margin of the VACTS of Table
# "generalparam" against the common cable inclination theta (all three cables alike), 0..80 deg.
# Its ACTS twin is inclination_acts.yaml (same system without winches); plot_inclination.py draws
# both: the paper reports the ACTS optimum near 50 deg and a different optimum for the VACTS.
# Winch mounted at the quadrotor centroid (conclusion (i): "as close to its centroid as possible"),
# 2 cm drum radius (conclusion (ii)), 2 cm axial offset of the coincident point.
vacts: 1
name: inclination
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
  - {path: "cables[*].inclination", values: {from: 0, to: 80, step: 1}}
