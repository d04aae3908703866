#pragma once
// The three valid base studies the path fuzzer resolves paths against (fuzz/study_path_fuzz.cpp),
// shared with the regression replay in tests/reliability_test.cpp: VACTS with a point mass, VACTS
// with a rigid payload, two cables on one quadrotor (meeting at its guide hole, docs/model.md
// §10b), fixed exit and per-quadrotor and per-cable overrides, and an ACTS. The first byte of a
// path input selects one (modulo kPathBaseCount).

#include <cstddef>

namespace vacts::fuzzcheck {

inline constexpr const char* kVacts = R"(vacts: 1
name: fuzz_vacts
system:
  quadrotor: {mass: 1.05, com: [0, 0, -0.02], arm_length: 0.125, k_f: 3.55e-6, k_m: 5.4e-8,
              thrust_min: 0.0, thrust_max: 4.5, inertia: [0.0123, 0.0123, 0.0224]}
  winch: {mass: 0.15, drum_radius: 0.02, torque_max: 0.5886, axial_offset: 0.02,
          mount: {offset: [0, 0, -0.05], rot_z: 0}}
  payload: {type: point, mass: 1.0}
  cables:
    - {quadrotor: 0, azimuth: 0, inclination: 50, length: 1.0}
    - {quadrotor: 1, azimuth: 120, inclination: 50, length: 1.0}
    - {quadrotor: 2, azimuth: -120, inclination: 50, length: 1.0}
)";

inline constexpr const char* kRigid = R"(vacts: 1
name: fuzz_rigid
system:
  quadrotor: {mass: 1.05, arm_length: 0.125, k_f: 3.55e-6, k_m: 5.4e-8, thrust_max: 4.5}
  winch: {mass: 0.15, drum_radius: 0.02, torque_max: 0.5886, exit: fixed, point: [0, 0, -0.064]}
  payload:
    type: rigid
    mass: 1.0
    com: [0, 0, -0.05]
    inertia: [0.01, 0.01, 0.02]
    attachments: [[0.1, 0, 0], [-0.05, 0.08, 0], [-0.05, -0.08, 0]]
  quadrotors: [{yaw: 10}, {yaw: 0, quadrotor: {mass: 1.2}}, {yaw: -10}]
  cables:
    - {quadrotor: 0, attachment: 0, azimuth: 0, inclination: 40, length: 1.2}
    - {quadrotor: 0, attachment: 1, azimuth: -4.9625213390, inclination: 45.1727028910,
       length: 1.3039568779}
    - {quadrotor: 1, attachment: 1, azimuth: 120, inclination: 50,
       mount: {offset: [0.02, 0, -0.05], rot_z: 45}}
    - {quadrotor: 2, attachment: 2, azimuth: -120, inclination: 50, tension_min: 0.5}
  required: {disturbance: {force: [0.1, 0.1, 0.2], moment: [0.01, 0.01, 0.01]}, moment_scale: 0.5}
)";

inline constexpr const char* kActs = R"(vacts: 1
name: fuzz_acts
system:
  quadrotor: {mass: 1.05, arm_length: 0.125, k_f: 3.55e-6, k_m: 5.4e-8, thrust_max: 4.5}
  attach: [0, 0, -0.03]
  payload: {type: point, mass: 0.5}
  cables:
    - {quadrotor: 0, azimuth: 0, inclination: 30}
    - {quadrotor: 1, azimuth: 180, inclination: 30}
)";

inline constexpr const char* kPathBases[] = {kVacts, kRigid, kActs};
inline constexpr std::size_t kPathBaseCount = 3;

}  // namespace vacts::fuzzcheck
