# A knee exoskeleton described for hexi (schema: docs/exoskeleton.md).
# Frames: z along the leg, pointing proximally; x forward; y to the left.
# Lengths below are in millimetres (length_unit), angles in degrees,
# masses in kg, inertias in kg*m^2 about the mass centre, tensions in N.
name: knee_exo_example
length_unit: mm

segments:
  - name: thigh_shell              # thigh cuff with its upright
    mass: 0.90
    com: [60, 0, -80]
    inertia: {ixx: 4.0e-3, iyy: 4.5e-3, izz: 1.5e-3, ixy: 0, ixz: 2.0e-4, iyz: 0}
    pose: {xyz: [0, 0, 0], rpy: [0, 0, 0]}     # initial pose in the model frame
    meshes:
      - file: m.stl
        unit: mm
        origin: {xyz: [0, 0, 0], rpy: [0, 0, 0]}
  - name: shank_upper              # upright below the knee hinge, carries the rail
    mass: 0.40
    com: [0, 40, -60]
    inertia: {ixx: 8.0e-4, iyy: 8.0e-4, izz: 1.0e-4}
  - name: shank_shell              # shank cuff, slides on the rail to fit the leg length
    mass: 0.60
    com: [55, 0, -60]
    inertia: {ixx: 2.0e-3, iyy: 2.2e-3, izz: 1.0e-3, ixy: 0, ixz: 1.0e-4, iyz: 0}
    meshes:
      - file: m.stl
        unit: mm

joints:
  - name: knee                     # the exoskeleton's hinge
    type: revolute
    parent: thigh_shell
    child: shank_upper
    origin: {xyz: [0, 0, -420], rpy: [0, 0, 0]}
    axis: [0, 1, 0]
    limits: [-5, 120]              # deg
  - name: shank_rail               # length adjustment, locked during a motion
    type: prismatic
    parent: shank_upper
    child: shank_shell
    origin: {xyz: [0, 0, -100]}
    axis: [0, 0, -1]
    limits: [0, 60]                # mm
    locked: true
    value: 25                      # mm

frames:
  - name: thigh_cuff_centre        # where the thigh cuff is tied to the human thigh
    segment: thigh_shell
    origin: {xyz: [80, 0, -80]}
  - name: shank_cuff_centre
    segment: shank_shell
    origin: {xyz: [65, 0, -60]}
  - name: knee_axis                # exoskeleton knee axis, for misalignment studies
    segment: thigh_shell
    origin: {xyz: [0, 0, -420], rpy: [0, 0, 0]}

cables:
  - name: knee_extension_assist    # pulls the shank forward over a pulley at the knee
    points:
      - {segment: thigh_shell, at: [90, 0, -200]}    # origin
      - {segment: thigh_shell, at: [95, 0, -400]}    # via point: pulley in front of the knee
      - {segment: shank_shell, at: [70, 0, -20]}     # insertion
    tension_file: knee_extension_assist.csv          # time,force (s, N)
  - name: gravity_compensation
    points:
      - {segment: thigh_shell, at: [-20, 0, -150]}
      - {segment: shank_upper, at: [-20, 0, -40]}
    tension: 30
