# Optimal winch placement (docs/optimize.md): the paper's VACTS case study (docs/model.md §7:
# three quadrotors, three winches, a 1 kg point mass, cables at 50 deg) with the five placement
# parameters of every winch free: mount offset x, y, z in F_j, rotation about z_j, drum radius.
# `vacts optimize studies/paper/winch_placement.yaml` maximises the capacity margin gamma at the
# hover configuration; the paper's conclusion (i) says the winch should sit close to the
# centroid and (ii) the drum radius should stay small.
vacts: 1
name: winch_placement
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
    mount: {offset: [0.03, 0, -0.05], rot_z: 0}
  payload: {type: point, mass: 1.0}
  cables:
    - {quadrotor: 0, azimuth: 0,    inclination: 50, length: 1.0}
    - {quadrotor: 1, azimuth: 120,  inclination: 50, length: 1.0}
    - {quadrotor: 2, azimuth: -120, inclination: 50, length: 1.0}
optimize:
  variables:
    - {path: "winch.mount.offset[0]", lower: -0.05, upper: 0.05}    # m, in F_j
    - {path: "winch.mount.offset[1]", lower: -0.05, upper: 0.05}    # m
    - {path: "winch.mount.offset[2]", lower: -0.08, upper: -0.03}   # m: below the propeller plane
    - {path: winch.mount.rot_z, lower: -90, upper: 90}              # deg
    - {path: winch.drum_radius, lower: 0.005, upper: 0.04}          # m
  global: {algorithm: direct_l, evaluations: 300, starts: 4}
  ipopt: {tol: 1.0e-8, max_iter: 200}
