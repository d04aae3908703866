# Reference study (scripts/reference/compare.py): winch mount offsets and RotZ swept together, with
# an extra RotY on one cable's own mount (cables[1].mount, merged key by key over winch.mount).
# Tangent exit, 2 cm axial offset, the case study's quadrotors (docs/model.md §7). 4 x 8 x 3 = 96 rows.
vacts: 1
name: ref_mount_offset_rotz
system:
  quadrotor: {mass: 1.05, com: [0, 0, -0.02], arm_length: 0.125, k_f: 3.55e-6, k_m: 5.4e-8,
              thrust_max: 4.5}
  winch:
    mass: 0.15
    drum_radius: 0.018
    com: [0.004, 0, 0.01]
    torque_max: 0.5886
    axial_offset: 0.02
    mount: {offset: [0, 0, 0], rot_z: 0}
  payload: {type: point, mass: 1.0}
  cables:
    - {quadrotor: 0, azimuth: 0,    inclination: 40, length: 1.0}
    - {quadrotor: 1, azimuth: 120,  inclination: 40, length: 1.2, mount: {rot_y: 15}}
    - {quadrotor: 2, azimuth: -120, inclination: 40, length: 0.8}
sweep:
  - {path: winch.mount.offset, values: [[0, 0, 0], [0.03, 0, -0.05], [-0.02, 0.03, -0.03], [0, -0.04, 0.01]]}
  - {path: winch.mount.rot_z, values: {from: 0, to: 315, step: 45}}
  - {path: "cables[*].inclination", values: [15, 35, 55]}
