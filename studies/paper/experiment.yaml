# The paper's experiment (section "Experimental results", Figs. realtracking and finalexp_l):
# 3 quadrotors with embedded winches carry a 0.67 kg point mass; the cable leaves each winch
# through a guide hole at x_I = [0, 0, -0.064] m in F_j (fixed exit). The system takes off and
# hovers, then the cable lengths go from 1.0 m to 1.4 m and back to 1.0 m by fifth-order
# polynomials while the payload is held in place. Main loop 50 Hz, attitude loop 200 Hz, winch speed
# limited to 70 % of its range. Values of docs/model.md §7; what the paper does not give (the
# inclination, the drum radius, the servo's no-load speed and reflected inertia, the timing) is
# chosen here and listed in docs/simulation.md.
#   vacts simulate studies/paper/experiment.yaml --out out/experiment
vacts: 1
name: experiment
system:
  gravity: 9.81
  quadrotor: {mass: 1.05, com: [0, 0, -0.02], arm_length: 0.125, k_f: 3.55e-6, k_m: 5.4e-8,
              thrust_min: 0.0, thrust_max: 4.5, inertia: [0.0123, 0.0123, 0.0224]}
  winch:
    mass: 0.15
    drum_radius: 0.02
    com: [0, 0, 0]
    torque_max: 0.5886          # FS5106R stall torque, 6 kg.cm
    exit: fixed
    point: [0, 0, -0.064]       # the guide hole of the V-shape bar
    drum_inertia: 5.0e-3        # servo rotor inertia reflected through its gearbox (kg m^2)
    speed_max: 6.5              # FS5106R no-load speed, ~0.16 s / 60 deg (rad/s)
  payload: {type: point, mass: 0.67}
  cables:
    - {quadrotor: 0, azimuth: 0,    inclination: 45, length: 1.0}
    - {quadrotor: 1, azimuth: 120,  inclination: 45, length: 1.0}
    - {quadrotor: 2, azimuth: -120, inclination: 45, length: 1.0}
simulate:
  integrator: rk4
  step: 0.001
  rates: {main: 50, attitude: 200}
  control: {cutoff: 2.0, damping: 1.0, winch_gain: 2.0, speed_fraction: 0.7,
            attitude_cutoff: 25.0, attitude_damping: 1.0, moment_feedforward: false}
  plant: {cable_stiffness: 2.0e4, cable_damping: 20.0, servo_gain: 0.5}
  measurement: {noise_position: 0.0, noise_velocity: 0.0, latency: 0.0, seed: 1}
  output: {every: 10}
  start: [0, 0, 0]
  waypoints:
    - {time: 6,  payload: [0, 0, 1.0]}      # take-off
    - {time: 10}                            # hover
    - {time: 20, lengths: [1.4, 1.4, 1.4]}  # lengthen
    - {time: 22}
    - {time: 32, lengths: [1.0, 1.0, 1.0]}  # shorten
    - {time: 35}
