# Reference study: fixed exit (a guide hole at winch.point, tau = t r_d), the prototype's 0.67 kg
# payload; the hole moved sideways, the drum radius and the stall torque swept so that some rows
# are limited by the winch torque and others by the propellers. 3 x 3 x 3 x 5 = 135 rows.
vacts: 1
name: ref_fixed_exit
system:
  quadrotor: {mass: 1.05, com: [0, 0, -0.02], arm_length: 0.125, k_f: 3.55e-6, k_m: 5.4e-8,
              thrust_max: 4.5}
  winch:
    mass: 0.15
    drum_radius: 0.02
    torque_max: 0.08
    exit: fixed
    point: [0, 0, -0.064]
    mount: {offset: [0, 0, -0.03]}
  payload: {type: point, mass: 0.67}
  cables:
    - {quadrotor: 0, azimuth: 0,    inclination: 45}
    - {quadrotor: 1, azimuth: 120,  inclination: 45}
    - {quadrotor: 2, azimuth: -120, inclination: 45}
sweep:
  - {path: "winch.point[0]", values: [0, 0.02, -0.03]}
  - {path: winch.drum_radius, values: [0.01, 0.02, 0.03]}
  - {path: winch.torque_max, values: [0.03, 0.08, 0.5886]}
  - {path: "cables[*].inclination", values: {from: 10, to: 70, step: 15}}
