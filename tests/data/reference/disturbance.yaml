# Reference study: the required set is a box (required.disturbance.force half-widths) around
# -(m_p g + f_e), with a swept external force f_e. gamma is the worst of the box's 8 vertices.
# 4 x 3 x 6 = 72 rows.
vacts: 1
name: ref_disturbance
system:
  quadrotor: {mass: 1.05, com: [0, 0, -0.02], arm_length: 0.125, k_f: 3.55e-6, k_m: 5.4e-8,
              thrust_max: 4.5}
  winch:
    mass: 0.15
    drum_radius: 0.01
    torque_max: 0.5886
    axial_offset: 0.02
    mount: {offset: [0.03, 0, -0.05], rot_z: 90}
  payload: {type: point, mass: 0.8}
  cables:
    - {quadrotor: 0, azimuth: 0,    inclination: 30}
    - {quadrotor: 1, azimuth: 120,  inclination: 30}
    - {quadrotor: 2, azimuth: -120, inclination: 30}
  required:
    force: [0, 0, 0]
    disturbance: {force: [0.2, 0.1, 0.3]}
sweep:
  - {path: required.disturbance.force, values: [[0, 0, 0], [0.2, 0.1, 0.3], [0.5, 0, 0], [0, 0, 1.0]]}
  - {path: "required.force[0]", values: [-0.4, 0, 0.7]}
  - {path: "cables[*].inclination", values: {from: 5, to: 55, step: 10}}
