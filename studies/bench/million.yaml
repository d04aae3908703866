# The 1,000,200-row workload of issue #16 (docs/sweep.md "Figures"): the paper's case study
# (docs/model.md §7, the system of studies/paper/drum_radius.yaml) with 10 drum radii x 4 winch
# rotations RotZ x 5 mount offsets x 5001 common inclinations. The inclination is the last axis,
# the fastest: consecutive rows differ in it alone.
#   scripts/sweep_throughput.sh [VACTS ...]  runs it with each program given, side by side
#   (--args --continuation: with continuation along the inclination, docs/model.md §11b)
vacts: 1
name: million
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
    mount: {offset: [0, 0, 0], rot_z: 0}
  payload: {type: point, mass: 1.0}
  cables:
    - {quadrotor: 0, azimuth: 0,    inclination: 50, length: 1.0}
    - {quadrotor: 1, azimuth: 120,  inclination: 50, length: 1.0}
    - {quadrotor: 2, azimuth: -120, inclination: 50, length: 1.0}
sweep:
  - {path: winch.drum_radius, values: {from: 0.005, to: 0.05, count: 10}}
  - {path: winch.mount.rot_z, values: [0, 45, 90, 135]}
  - {path: winch.mount.offset, values: [[0, 0, 0], [0.03, 0, 0], [0, 0.03, 0], [0, 0, -0.05], [0.03, 0, -0.05]]}
  - {path: "cables[*].inclination", values: {from: 0, to: 80, count: 5001}}
