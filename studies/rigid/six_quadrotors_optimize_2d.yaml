# The six-quadrotor rigid payload of six_quadrotors_optimize.yaml with two design variables: the
# common inclination and the height of the ACTS attachment below each quadrotor (m, F_j).
#   vacts optimize studies/rigid/six_quadrotors_optimize_2d.yaml
#   vacts sweep    studies/rigid/six_quadrotors_optimize_2d.yaml  (the dense grid it is checked against)
vacts: 1
name: six_quadrotors_optimize_2d
system:
  quadrotor: {mass: 1.05, com: [0, 0, -0.02], arm_length: 0.125, k_f: 3.55e-6, k_m: 5.4e-8,
              thrust_min: 0.0, thrust_max: 4.5}
  payload:
    type: rigid
    mass: 2.0
    com: [0, 0, 0]
    inertia: [0.05, 0.05, 0.08]
    attachments: [[0.2, 0, 0], [0.1, 0.17320508, 0], [-0.1, 0.17320508, 0], [-0.2, 0, 0],
                  [-0.1, -0.17320508, 0], [0.1, -0.17320508, 0]]
  cables:
    - {quadrotor: 0, attachment: 0, azimuth: 30,   inclination: 40}
    - {quadrotor: 1, attachment: 1, azimuth: 30,   inclination: 40}
    - {quadrotor: 2, attachment: 2, azimuth: 150,  inclination: 40}
    - {quadrotor: 3, attachment: 3, azimuth: 150,  inclination: 40}
    - {quadrotor: 4, attachment: 4, azimuth: -90,  inclination: 40}
    - {quadrotor: 5, attachment: 5, azimuth: -90,  inclination: 40}
optimize:
  variables:
    - {path: "cables[*].inclination", lower: 5, upper: 75}   # deg
    - {path: "attach[2]", lower: -0.1, upper: 0.0}  # m, below the body (F_j)
  global: {algorithm: direct_l, evaluations: 60, starts: 3}
  ipopt: {tol: 1.0e-9, max_iter: 200}
sweep:
  - {path: "attach[2]", values: {from: -0.1, to: 0.0, count: 101}}
  - {path: "cables[*].inclination", values: {from: 5, to: 75, count: 701}}
