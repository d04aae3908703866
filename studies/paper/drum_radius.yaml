# The paper's Fig. "case1" (section "Comparison", conclusions (i) and (ii)): capacity margin of the
# VACTS of Table "generalparam" against the drum radius r_d, for several winch mounts (offset x_w of
# the winch frame in F_j, and its rotation RotZ about z_j), with the coincident point 2 cm along the
# drum axis (axial_offset). The common inclination is swept too, so that the plot can show the
# margin both at the paper's ACTS optimum (50 deg) and at the best inclination of every design.
# Values the paper leaves open are those of docs/model.md §7.
vacts: 1
name: drum_radius
system:
  gravity: 9.81
  quadrotor: {mass: 1.05, com: [0, 0, -0.02], arm_length: 0.125, k_f: 3.55e-6, k_m: 5.4e-8,
              thrust_min: 0.0, thrust_max: 4.5, inertia: [0.0123, 0.0123, 0.0224]}
  winch:
    mass: 0.15
    drum_radius: 0.02
    com: [0, 0, 0]
    torque_max: 0.5886          # 6 kg.cm
    axial_offset: 0.02          # 2 cm along the drum axis x_w (Fig. case1 caption)
    exit: tangent
    side: 1
    mount: {offset: [0, 0, 0], rot_z: 0}
  payload: {type: point, mass: 1.0}
  cables:
    - {quadrotor: 0, azimuth: 0,    inclination: 50, length: 1.0}
    - {quadrotor: 1, azimuth: 120,  inclination: 50, length: 1.0}
    - {quadrotor: 2, azimuth: -120, inclination: 50, length: 1.0}
sweep:
  - {path: winch.mount.offset, values: [[0, 0, 0], [0.03, 0, 0], [0, 0.03, 0], [0, 0, -0.05], [0.03, 0, -0.05]]}
  - {path: winch.mount.rot_z, values: [0, 90]}
  - {path: winch.drum_radius, values: {from: 0.005, to: 0.05, count: 19}}
  - {path: "cables[*].inclination", values: {from: 0, to: 80, step: 2}}
