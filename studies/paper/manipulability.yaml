# The paper's Fig. "invw" (comparison (iii)): the reciprocal 1/w_s of the manipulability index
# (eq:manipulability, eq:normJ) of the VACTS against the common cable inclination. Its ACTS twin is
# manipulability_acts.yaml; plot_manipulability.py draws both ("the lower, the better").
# The cable length is swept too: J_norm scales the angle rows by l_i, so w_s should not depend on
# it, and the plot checks that it does not.
vacts: 1
name: manipulability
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
  - {path: "cables[*].length", values: [0.5, 1.0, 2.0]}
  - {path: "cables[*].inclination", values: {from: 1, to: 89, step: 1}}
