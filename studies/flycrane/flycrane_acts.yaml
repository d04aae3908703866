# FlyCrane (Manubens et al., "Motion planning for 6-D manipulation with aerial towed-cable
# systems", RSS 2013): a rigid payload of 1.2 kg hangs from three quadrotors, each holding two
# fixed-length cables to two neighbouring attachment points of the payload (six cables, a 6-D
# wrench). The attachment points are 0.3 m from the payload centre at azimuths 90, 210 and 330 deg;
# quadrotor j sits between attachments j and j+1, 0.55 m from the payload's vertical axis and 1 m
# above it, placed by `position` (docs/model.md §10b): the cables' directions and lengths follow
# from it, and the two cables of one quadrotor meet at its attachment point by construction.
# ACTS: no winch, both cables end at `attach` (below the quadrotor centre).
# The quadrotor is the paper's case-study one (Table "generalparam") with f_max = 6 N per
# propeller: with the paper's 4.5 N this payload is not carried with any margin.
vacts: 1
name: flycrane_acts
system:
  quadrotor: {mass: 1.05, com: [0, 0, -0.02], arm_length: 0.125, k_f: 3.55e-6, k_m: 5.4e-8,
              thrust_max: 6.0}
  attach: [0, 0, -0.05]
  payload:
    type: rigid
    mass: 1.2
    inertia: [0.02, 0.02, 0.04]
    attachments: [[0, 0.3, 0], [-0.2598076211353316, -0.15, 0], [0.2598076211353316, -0.15, 0]]
  quadrotors:
    - {position: [-0.4763139720814412, 0.275, 1.0]}   # 0.55 m at azimuth 150 deg
    - {position: [0, -0.55, 1.0]}                     # 270 deg
    - {position: [0.4763139720814412, 0.275, 1.0]}    # 30 deg
  cables:
    - {quadrotor: 0, attachment: 0}
    - {quadrotor: 0, attachment: 1}
    - {quadrotor: 1, attachment: 1}
    - {quadrotor: 1, attachment: 2}
    - {quadrotor: 2, attachment: 2}
    - {quadrotor: 2, attachment: 0}
  required:
    disturbance: {force: [0.5, 0.5, 0.5], moment: [0.05, 0.05, 0.05]}
    moment_scale: 0.3           # L = the attachment radius: moments / L are forces at the rim
analysis: {polygon_rays: 64}
