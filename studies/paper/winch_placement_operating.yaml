# Winch placement over an operating set (docs/optimize.md): the paper's VACTS case study
# (docs/model.md §7) with the five placement parameters of every winch free (mount offset x, y,
# z in F_j, rotation about z_j, drum radius), and the design must serve 10 configurations:
# payload 0.5..1.3 kg x cable inclination 40 or 50 deg. The objective is the worst capacity
# margin over the 10; every quadrotor must stay within 0.85 m of the payload horizontally and
# every cable must keep a tension_max of at least 4 N. Used by benchmarks/optimize_bench.cpp.
vacts: 1
name: winch_placement_operating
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
  operating:                      # Cartesian product, first axis slowest: 5 x 2 = 10
    - {path: payload.mass, values: [0.5, 0.7, 0.9, 1.1, 1.3]}
    - {path: "cables[*].inclination", values: [40, 50]}
  constraints:
    footprint_radius: 0.85          # m: every quadrotor within 0.85 m of the payload, horizontally
    bounds:
      - {quantity: "cables[*].tension_max", min: 4.0}   # N: keep every cable able to pull 4 N
  global: {algorithm: direct_l, evaluations: 300, starts: 4}
  ipopt: {tol: 1.0e-8, max_iter: 200}
