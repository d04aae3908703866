# Reference study: with f_min = 2.8-3.3 N of f_max = 4.5 N and a fixed exit off the axis, some
# cables have a tension space that is a single piece narrower than 1/15 of the scanned range
# [0, t_cap ~ 10 N], e.g. T_1 = [0.009, 0.61] N at 74 deg, that lies between two samples of a
# 16-point scan. Found by a random search with the reference. vacts before 94cc7e2 reported T
# empty and 10 of these rows infeasible; since 94cc7e2 every row agrees.
# 6 x 13 = 78 rows.
vacts: 1
name: ref_narrow_T
system:
  quadrotor: {mass: 1.098, com: [-0.008, 0.0057, -0.0226], arm_length: 0.125, k_f: 3.55e-6,
              k_m: 5.4e-8, thrust_min: 3.0, thrust_max: 4.5}
  winch:
    mass: 0.15
    drum_radius: 0.0052
    torque_max: 0.109
    exit: fixed
    point: [0.009, 0.0088, -0.0501]
    mount: {offset: [0.0304, 0.0028, 0.0182], rot_z: -130.8}
  payload: {type: point, mass: 0.5}
  cables:
    - {quadrotor: 0, azimuth: -10.28, inclination: 72}
    - {quadrotor: 1, azimuth: 110,    inclination: 72}
    - {quadrotor: 2, azimuth: -130,   inclination: 72}
sweep:
  - {path: quadrotor.thrust_min, values: {from: 2.8, to: 3.3, step: 0.1}}
  - {path: "cables[*].inclination", values: {from: 66, to: 78, step: 1}}
