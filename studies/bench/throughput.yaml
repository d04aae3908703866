# Throughput workload of the batch engine: the paper's case study (docs/model.md §7: three
# quadrotors with one winch each, tangent exit, a 1 kg point mass, azimuths 0, 120, -120 deg) with
# the drum radius and the common inclination swept, 1000 x 3000 = 3 million rows.
#   scripts/sweep_throughput.sh --study studies/bench/throughput.yaml [VACTS ...]  runs it
#   benchmarks/sweep_bench.cpp                                   reads it with 100 x 2000 rows
# tests/support/case_study.hpp reads its system (everything above `sweep:`) as the case study
# that tests/sweep_test.cpp and tests/reliability_test.cpp sweep in their own ways: keep the
# `sweep:` line last but for the axes, and keep the counts as `count: N`.
vacts: 1
name: throughput
system:
  quadrotor: {mass: 1.05, com: [0, 0, -0.02], arm_length: 0.125, k_f: 3.55e-6, k_m: 5.4e-8,
              thrust_min: 0.0, thrust_max: 4.5}
  winch: {mass: 0.15, drum_radius: 0.02, torque_max: 0.5886, axial_offset: 0.02}
  payload: {type: point, mass: 1.0}
  cables:
    - {quadrotor: 0, azimuth: 0,    inclination: 50}
    - {quadrotor: 1, azimuth: 120,  inclination: 50}
    - {quadrotor: 2, azimuth: -120, inclination: 50}
sweep:
  - {path: winch.drum_radius, values: {from: 0.005, to: 0.05, count: 1000}}
  - {path: "cables[*].inclination", values: {from: 0, to: 80, count: 3000}}
