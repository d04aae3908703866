# The paper's Fig. "4space": the four spaces of the wrench analysis of one VACTS configuration of
# Table "generalparam" (no sweep; run with `vacts analyze four_spaces.yaml --json`):
# P (per-quadrotor propeller forces against their bounds [f_min, f_max]), H (the thrust f_z each
# quadrotor can give for its moment demand), T (the box of cable tensions) and W_a (the available
# wrench set, a zonotope here) with the required wrench -m_p g. plot_four_spaces.py draws them.
# Configuration: inclination 50 deg (the paper's ACTS optimum) with the winch design that
# `vacts optimize studies/paper/winch_placement.yaml` finds there (rounded to 0.1 mm, 0.01 deg):
# mount offset [-12.8, -26.2, -33.5] mm, RotZ 19.75 deg, drum radius 19.1 mm; coincident point
# 2 cm along the drum axis. With the winch at the centroid instead, the margin at 50 deg is
# negative (see inclination.png): this design shows what the four spaces look like when it holds.
vacts: 1
name: four_spaces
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
