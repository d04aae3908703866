# Comparison (ii): the VACTS in a corridor of limited width. The VACTS can shorten its cables, so
# it keeps its best inclination where the fixed-length ACTS (corridor_acts.yaml) cannot.
# The sweep gives the capacity margin of every (cable length, inclination) pair; the corridor
# itself is applied by plot_corridor.py from the footprint geometry (documented there and in
# studies/README.md): for each width w it keeps the rows whose footprint fits in w and takes the
# best capacity margin. Cable lengths 0.4..1.4 m: the prototype flew 1.0..1.4 m.
# The VACTS is the one worth building: the winch design `vacts optimize winch_placement.yaml`
# finds at 50 deg (as in four_spaces.yaml: offset [-12.8, -26.2, -33.5] mm, RotZ 19.75 deg, drum
# radius 19.1 mm). With the winch at the centroid its best margin is only 0.21 N (inclination.yaml)
# and no corridor can favour it.
vacts: 1
name: corridor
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
sweep:
  - {path: "cables[*].length", values: {from: 0.4, to: 1.4, count: 11}}
  - {path: "cables[*].inclination", values: {from: 0, to: 80, step: 1}}
