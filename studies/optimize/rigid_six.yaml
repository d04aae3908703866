# Rigid payload held by six quadrotors, one cable each (6-D wrench space, s_j = 1; docs/optimize.md,
# docs/model.md §12b). The smooth (Ipopt) formulation covers point masses only, so `vacts optimize`
# routes this study to the derivative-free path (NLopt DIRECT-L, then SBPLX on wrench::analyze's
# margin) and says so in the summary and optimum.json. Attachments on a 0.3 m circle, cables
# twisted +-40 deg from radial (radial cables give W_a no z-moment: a flat set, gamma = -inf).
vacts: 1
name: rigid_six
system:
  quadrotor: {mass: 1.05, com: [0, 0, -0.02], arm_length: 0.125, k_f: 3.55e-6, k_m: 5.4e-8,
              thrust_max: 4.5, inertia: [0.0123, 0.0123, 0.0224]}
  attach: [0, 0, -0.05]
  payload:
    type: rigid
    mass: 1.2
    inertia: [0.02, 0.02, 0.04]
    attachments: [[0.3, 0, 0], [0.15, 0.259807621135, 0], [-0.15, 0.259807621135, 0],
                  [-0.3, 0, 0], [-0.15, -0.259807621135, 0], [0.15, -0.259807621135, 0]]
  cables:
    - {quadrotor: 0, attachment: 0, azimuth: 40, inclination: 30, length: 1.0}
    - {quadrotor: 1, attachment: 1, azimuth: 20, inclination: 30, length: 1.0}
    - {quadrotor: 2, attachment: 2, azimuth: 160, inclination: 30, length: 1.0}
    - {quadrotor: 3, attachment: 3, azimuth: 140, inclination: 30, length: 1.0}
    - {quadrotor: 4, attachment: 4, azimuth: 280, inclination: 30, length: 1.0}
    - {quadrotor: 5, attachment: 5, azimuth: 260, inclination: 30, length: 1.0}
  required: {moment_scale: 0.3}
sweep:
  - {path: "cables[*].inclination", values: {from: 5, to: 70, step: 0.5}}
optimize:
  variables:
    - {path: "cables[*].inclination", lower: 5, upper: 70}
  global: {algorithm: direct_l, evaluations: 40, starts: 2}
  # The derivative-free path on purpose (studies/rigid/ holds the smooth 6-D formulation of the
  # same kind of system): the two are checked against the same kind of dense sweep.
  method: derivative_free
  derivative_free: {algorithm: sbplx}
