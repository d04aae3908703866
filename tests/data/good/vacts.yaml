# A VACTS with per-quadrotor and per-cable overrides and a two-axis sweep.
vacts: 1
name: vacts_overrides
system:
  gravity: 9.8
  quadrotor: {mass: 1.05, com: [0, 0, -0.02], arm_length: 0.125, k_f: 3.55e-6, k_m: 5.4e-8,
              thrust_min: 0.1, thrust_max: 4.5, inertia: [0.0123, 0.0123, 0.0224]}
  winch:
    mass: 0.15
    drum_radius: 0.02
    torque_max: 0.5886
    axial_offset: 0.02
    side: -1
    mount: {offset: [0, 0, -0.05], rot_z: 90}
  payload: {type: point, mass: 1.0, position: [0, 0, 1]}
  quadrotors:
    - {yaw: 30}
    - {quadrotor: {mass: 1.2, thrust_max: 5.0}, winch: {drum_radius: 0.03, mount: {rot_z: 45}}}
    - {winch: {torque_max: 0.4}}
  cables:
    - {quadrotor: 0, azimuth: 0, inclination: 50, length: 1.5, tension_min: 0.5, tension_max: 30}
    - {quadrotor: 1, azimuth: 120, inclination: 40}
    - {quadrotor: 2, azimuth: -120, inclination: 60, mount: {offset: [0.01, 0, -0.05]}}
  required: {force: [0.5, 0, 0], disturbance: {force: [1, 1, 0.5]}, moment_scale: 0.5}
sweep:
  - {path: winch.drum_radius, values: {from: 0.01, to: 0.05, count: 5}}
  - {path: "cables[*].inclination", values: {from: 0, to: 1, step: 0.1}}
