# The paper's case study (Table "generalparam"): a VACTS of three quadrotors with one winch each,
# carrying a 1 kg point mass, every cable at the common inclination of 50 deg (the ACTS optimum
# of the paper's comparison). One configuration, no sweep: `vacts check` and `vacts analyze`
# read it as the reference system. "paper" = the paper's Table generalparam;
# "docs/model.md §7" = a value the paper does not give, fixed in docs/model.md §7 of this repository.
vacts: 1
name: case_study
system:
  gravity: 9.81                 # docs/model.md §1: g0 = 9.81 m/s^2
  quadrotor:
    mass: 1.05                  # paper: m_q = 1.05 kg (body without winch)
    com: [0, 0, -0.02]          # paper: x_Q = [0, 0, -0.02] m in F_j
    arm_length: 0.125           # docs/model.md §7: r = 0.125 m
    k_f: 3.55e-6                # docs/model.md §7: identified thrust coefficient (N s^2/rad^2)
    k_m: 5.4e-8                 # docs/model.md §7: identified drag-moment coefficient (N m s^2/rad^2)
    thrust_min: 0.0             # docs/model.md §7: f_min = 0 N
    thrust_max: 4.5             # paper: f_max = 4.5 N per propeller
  winch:
    mass: 0.15                  # paper: m_w = 0.15 kg per winch
    drum_radius: 0.02           # paper case study: r_d = 2 cm
    com: [0, 0, 0]              # paper: x_A = 0 (winch COM at the origin of F_w)
    torque_max: 0.5886          # paper: tau_max = 6 kg.cm = 0.5886 N m
    axial_offset: 0.02          # paper: coincident point 2 cm along the drum axis (a)
    exit: tangent               # docs/model.md §3: default exit model
    side: 1                     # docs/model.md §7: side +1
    mount: {offset: [0, 0, 0], rot_z: 0}   # defaults: winch frame at J, no rotation
  payload: {type: point, mass: 1.0}        # paper: m_p = 1 kg point mass
  quadrotors: [{yaw: 0}, {yaw: 0}, {yaw: 0}]   # docs/model.md §7: yaw 0
  cables:                       # paper: azimuths 0, 120, -120 deg; inclination 50 deg
    - {quadrotor: 0, azimuth: 0,    inclination: 50, length: 1.0, tension_min: 0}   # docs/model.md §7: tension_min 0
    - {quadrotor: 1, azimuth: 120,  inclination: 50, length: 1.0, tension_min: 0}
    - {quadrotor: 2, azimuth: -120, inclination: 50, length: 1.0, tension_min: 0}
