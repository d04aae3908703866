# FlyCrane-like height optimisation (docs/optimize.md, docs/model.md §12b): a rigid 1.2 kg payload,
# three attachment points 0.3 m from its centre, three ACTS quadrotors each holding two cables
# (s_j = 2) that meet 5 cm under J. The quadrotors sit 0.55 m from the axis at azimuths 60, 180,
# 300 deg; the one design variable is their common height J_z above the payload,
# `quadrotors[*].position[2]`, which rewrites every cable's azimuth, inclination and length so that
# the two cables of each quadrotor stay closed. The margin is not smooth (polygon tension sets):
# derivative-free path at polygon_rays 64 (the Minkowski-facet path of docs/model.md §10a: ~0.2 ms an analysis).
vacts: 1
name: flycrane_height
system:
  quadrotor: {mass: 1.05, com: [0, 0, -0.02], arm_length: 0.125, k_f: 3.55e-6, k_m: 5.4e-8,
              thrust_max: 4.5, inertia: [0.0123, 0.0123, 0.0224]}
  attach: [0, 0, -0.05]
  payload:
    type: rigid
    mass: 1.2
    inertia: [0.02, 0.02, 0.04]
    attachments: [[0.3, 0, 0], [-0.15, 0.259807621135, 0], [-0.15, -0.259807621135, 0]]
  cables:
    - {quadrotor: 0, attachment: 0, azimuth: 93.0044915989, inclination: 29.2985567693, length: 0.974679434481}
    - {quadrotor: 0, attachment: 1, azimuth: 26.9955084011, inclination: 29.2985567693, length: 0.974679434481}
    - {quadrotor: 1, attachment: 1, azimuth: -146.995508401, inclination: 29.2985567693, length: 0.974679434481}
    - {quadrotor: 1, attachment: 2, azimuth: 146.995508401, inclination: 29.2985567693, length: 0.974679434481}
    - {quadrotor: 2, attachment: 2, azimuth: -26.9955084011, inclination: 29.2985567693, length: 0.974679434481}
    - {quadrotor: 2, attachment: 0, azimuth: -93.0044915989, inclination: 29.2985567693, length: 0.974679434481}
  required: {moment_scale: 0.3}
optimize:
  variables:
    - {path: "quadrotors[*].position[2]", lower: 0.4, upper: 1.4}
  global: {algorithm: direct_l, evaluations: 60, starts: 2}
  derivative_free: {algorithm: sbplx, evaluations: 300, xtol: 1.0e-6, polygon_rays: 64}
