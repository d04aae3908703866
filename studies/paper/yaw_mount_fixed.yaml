# Best yaw per configuration (docs/results.md "Best yaw", docs/model.md §12b): the case study
# (VACTS) with the optimised winch design of winch_placement.yaml, at yaw 0, inclination 0..80 deg step 2.
# The yaw-0 reference of yaw_mount.yaml (analysis: {yaw: fixed}, the default, written out);
# scripts/plot_yaw.py draws both.
vacts: 1
name: yaw_mount_fixed
system:
  gravity: 9.81
  quadrotor: {mass: 1.05, com: [0, 0, -0.02], arm_length: 0.125, k_f: 3.55e-6, k_m: 5.4e-8,
              thrust_min: 0.0, thrust_max: 4.5, inertia: [0.0123, 0.0123, 0.0224]}
  winch:
    mass: 0.15
    drum_radius: 0.0191
    com: [0, 0, 0]
    torque_max: 0.5886
    axial_offset: 0.02
    exit: tangent
    side: 1
    mount: {offset: [-0.0128, -0.0262, -0.0335], rot_z: 19.75}
  payload: {type: point, mass: 1.0}
  cables:
    - {quadrotor: 0, azimuth: 0,    inclination: 50, length: 1.0}
    - {quadrotor: 1, azimuth: 120,  inclination: 50, length: 1.0}
    - {quadrotor: 2, azimuth: -120, inclination: 50, length: 1.0}
analysis: {yaw: fixed}
sweep:
  - {path: "cables[*].inclination", values: {from: 0, to: 80, step: 2}}
