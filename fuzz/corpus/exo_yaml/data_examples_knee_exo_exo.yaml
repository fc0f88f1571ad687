# The stair-assist knee exoskeleton of the thesis' chapter 5 (HTWK Leipzig), right leg, for
# hexi (schema: docs/exoskeleton.md). Written by scripts/make-knee-exo-example; see README.md
# in this folder. The masses are the thesis' (Table 3); the shapes, mass centres, inertias
# and lengths are estimates (no CAD of the device is public), the rails set for the subject
# of study.yaml (gait2392 scaled to 1.75 m), not the thesis' participant (its Table 4).
#
# Frames of every segment: x forward, y to the left (medial for this right leg), z along the
# leg towards the hip (at the standing reference pose: x = ground x, y = -ground z,
# z = ground y; in a gait2392 body's frame that is rpy [-90, 0, 0]). The rails run 75 mm
# lateral of the leg's axis; the e-knee's and e-ankle's axes are the rails' y axes, through
# the human knee (tibia origin) and ankle (talus origin) at the reference pose.
# Lengths in mm (length_unit), angles in degrees, masses in kg, inertias in kg m^2 about
# the mass centre (estimates: shells, bars and a plate of these masses).
name: stair_assist_knee_exo
length_unit: mm

segments:
  - name: e_shank                  # shank interface: cuff of radius 65 mm in front of the shin + straps; the root
    mass: 1.08                     # (its pose and the two joint angles are the exoskeleton's 8 coordinates)
    com: [45, 0, -60]
    inertia: {ixx: 3.60e-03, iyy: 3.20e-03, izz: 4.60e-03}
    pose: {xyz: [-73.111, 414.522, 81.181], rpy: [-90, 0, 0]}   # standing reference
    meshes:
      - {file: m.stl, unit: mm}   # z = 0 (top) ... -120 mm, shell centred on +x (front)
  - name: shank_upper_rail         # lateral rail from the e-knee (origin) down past the shank cuff
    mass: 0.17
    com: [0, 0, -70]
    inertia: {ixx: 3.20e-04, iyy: 3.20e-04, izz: 1.00e-05}
  - name: thigh_rail               # lateral rail from the e-knee (origin) up to the thigh cuff
    mass: 0.82
    com: [0, 0, 110]
    inertia: {ixx: 4.30e-03, iyy: 4.30e-03, izz: 5.00e-05}
  - name: e_thigh                  # thigh interface: conical cuff in front of the thigh, straps, the motor
    mass: 3.56
    com: [50, 0, -80]
    inertia: {ixx: 2.00e-02, iyy: 2.20e-02, izz: 1.60e-02}
    meshes:
      - {file: m.stl, unit: mm}   # z = 0 (top) ... -160 mm, inner radius 80 -> 72 mm
  - name: shank_lower_rail         # lateral rail from the e-ankle (origin) up to the shank upper rail
    mass: 0.24
    com: [0, 0, 140]
    inertia: {ixx: 1.60e-03, iyy: 1.60e-03, izz: 1.00e-05}
  - name: foot_rail                # short link from the e-ankle (origin) to the foot
    mass: 0.05
    com: [20, 30, -30]
    inertia: {ixx: 2.00e-05, iyy: 2.00e-05, izz: 2.00e-05}
  - name: e_foot                   # foot interface: a base plate under the shoe and a strap over the instep
    mass: 0.17                     # origin: centre of the base's top surface (x forward, y left, z up)
    com: [0, 0, -4]
    inertia: {ixx: 1.40e-04, iyy: 9.60e-04, izz: 1.10e-03}
    meshes:
      - {file: m.stl, unit: mm}      # 260 x 100 x 8 mm plate, top at z = 0
      - file: m.stl              # over the instep: mesh x up, mesh z forward (x = 10 ... 50 mm)
        unit: mm
        origin: {xyz: [50, 0, 42], rpy: [0, -90, 180]}

joints:
  - name: shank_cuff_slide         # rail: the shank cuff's top 60 mm below the e-knee (thesis Table 4:
    type: prismatic                #   13.5 cm "between shank upper rail and e-shank" for its participant)
    parent: e_shank
    child: shank_upper_rail
    origin: {xyz: [0, -75, 0]}
    axis: [0, 0, 1]
    limits: [30, 150]
    locked: true
    value: 60
  - name: e_knee                   # revolute, the rails' y axis; positive = knee flexion
    type: revolute
    parent: shank_upper_rail
    child: thigh_rail
    origin: {xyz: [0, 0, 0]}
    axis: [0, -1, 0]
    limits: [-5, 120]
  - name: thigh_cuff_slide         # rail: the thigh cuff's lower edge 80 mm above the e-knee (Table 4:
    type: prismatic                #   2.0 cm "between thigh rail and e-thigh")
    parent: thigh_rail
    child: e_thigh
    origin: {xyz: [4.374861, 75, 160]}   # the cuff's axis 4.374861 mm in front of the knee
    axis: [0, 0, 1]
    limits: [20, 150]
    locked: true
    value: 80
  - name: shank_length             # rail: e-knee to e-ankle (Table 4: 41.0 cm)
    type: prismatic
    parent: shank_upper_rail
    child: shank_lower_rail
    origin: {xyz: [0, 0, 0]}
    axis: [0, 0, -1]
    limits: [360, 460]
    locked: true
    value: 418.055556
  - name: e_ankle                  # revolute, the rails' y axis; positive = dorsiflexion
    type: revolute
    parent: shank_lower_rail
    child: foot_rail
    origin: {xyz: [0, 0, 0]}
    axis: [0, -1, 0]
    limits: [-40, 40]
  - name: foot_height              # rail: the foot base's top 56.46599 mm below the e-ankle (Table 4: e-ankle
    type: prismatic                #   7.5 cm above the ground), its centre 50 mm in front of it
    parent: foot_rail
    child: e_foot
    origin: {xyz: [50, 67.3, 0]}
    axis: [0, 0, -1]
    limits: [40, 90]
    locked: true
    value: 56.46599

frames:                            # the kinematic-joint (KJ) frames of the thesis (ch. 5.2.4, Figure 15):
  - name: thigh_kj                 # on the thigh cuff's axis, at its middle
    segment: e_thigh
    origin: {xyz: [0, 0, -80]}
  - name: shank_kj                 # on the shank cuff's axis, at its middle
    segment: e_shank
    origin: {xyz: [0, 0, -60]}
  - name: foot_kj                  # centre of the foot base's top
    segment: e_foot
    origin: {xyz: [0, 0, 0]}
  - name: e_knee_axis              # on the e-knee's axis, at the rail
    segment: thigh_rail
    origin: {xyz: [0, 0, 0]}

cables:
  - name: knee_assist              # anterior to the knee, pulled by the motor on the e-thigh in stance
    points:
      - {segment: e_thigh, at: [100, 0, -60]}          # the motor's spool, in front of the thigh cuff
      - {segment: thigh_rail, at: [90, 75, 30]}      # guide 30 mm above the knee, 90 mm in front of it
      - {segment: e_shank, at: [90, 0, 30]}           # insertion 30 mm below the knee, 90 mm in front of it
    tension_file: tension.csv      # synthetic stance-phase profile (time,force: s, N)
