# Reference study: four quadrotors (m = n = 4): the zonotope has 4 generators (6 pairs of facets) and
# the manipulability goes through the pseudo-inverse of the 12 x 11 matrix A (docs/model.md §6:
# product of the 11 largest singular values of J_norm). Per-quadrotor winch overrides and per-cable
# mounts. 3 x 4 x 6 = 72 rows.
vacts: 1
name: ref_four_cables
system:
  quadrotor: {mass: 1.05, com: [0, 0, -0.02], arm_length: 0.125, k_f: 3.55e-6, k_m: 5.4e-8,
              thrust_max: 4.5}
  winch:
    mass: 0.15
    drum_radius: 0.02
    torque_max: 0.2
    axial_offset: 0.02
    mount: {offset: [0, 0, -0.02]}
  payload: {type: point, mass: 1.6}
  quadrotors:
    - {yaw: 0}
    - {yaw: 90, winch: {drum_radius: 0.012, mount: {rot_z: 45}}}
    - {yaw: 180}
    - {yaw: -90, winch: {side: -1}}
  cables:
    - {quadrotor: 0, azimuth: 0,   inclination: 35, length: 1.0}
    - {quadrotor: 1, azimuth: 90,  inclination: 35, length: 1.3, mount: {offset: [0.02, 0, -0.02]}}
    - {quadrotor: 2, azimuth: 180, inclination: 35, length: 0.9}
    - {quadrotor: 3, azimuth: 270, inclination: 35, length: 1.1, mount: {rot_z: -30}}
sweep:
  - {path: "cables[3].azimuth", values: [240, 270, 300]}
  - {path: winch.mount.rot_z, values: [0, 60, 120, 200]}
  - {path: "cables[*].inclination", values: {from: 10, to: 60, count: 6}}
