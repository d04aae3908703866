# optimize: and simulate: sections are kept raw for their areas; winch: null is an ACTS.
vacts: 1
name: sections
system:
  quadrotor: {mass: 1.05, arm_length: 0.125, k_f: 3.55e-6, k_m: 5.4e-8, thrust_max: 4.5}
  winch: null
  payload: {mass: 1.0}
  cables:
    - {quadrotor: 0, azimuth: 0, inclination: 50}
    - {quadrotor: 1, azimuth: 120, inclination: 50}
    - {quadrotor: 2, azimuth: -120, inclination: 50}
optimize:
  variables: [{path: "cables[*].inclination", lower: 0, upper: 80}]
simulate:
  duration: 2.0
