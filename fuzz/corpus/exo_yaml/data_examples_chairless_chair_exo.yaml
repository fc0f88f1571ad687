# A Chairless-Chair-like wearable sitting support for hexi (schema: docs/exoskeleton.md),
# for the subject of the thesis' first two studies (ch. 3 and 4). Written by
# scripts/make-chair-example; see README.md in this folder for what is from the thesis and
# what is estimated. No public CAD of the Chairless Chair exists: this is a parametric
# stand-in of the right size and mass, not the product.
#
# Two legs, each: a knee-like hinge 50 mm behind the human knee's axis (locked: its angle
# sets the sitting height); an upper frame, a straight tube from the hinge up behind the
# thigh, leaning back 13.9 deg from the thigh's axis, carrying the seat through a slotted
# joint (a locked prismatic joint: the seat slides along the tube); a seat parallel to the
# thigh under it; a lower frame, a straight 420 mm tube from the hinge down behind the calf
# to the heel, where it stands on the floor 3-6 cm behind the heel (the product's frames are
# shaped around the calf; these are straight bars between the same ends).
#
# Frames of every segment: x forward (towards the front of the leg), y to the left,
# z along the frame towards the hip; the seat's frame is that of `hexi shape seat`:
# origin at the centre of the seat's top surface, x towards the front of the seat (the
# knee), y to the left, z up (towards the thigh).
# Lengths in mm (length_unit), angles in degrees, masses in kg, inertias in kg m^2 about
# the mass centre. Masses and inertias are estimates (uniform bars and plates): 1.1 kg a leg,
# 2.2 kg in all, within the 2-2.4 kg quoted for the product (docs/METHODS.md).
name: chairless_chair_example
length_unit: mm

segments:
  # ---- right leg
  - name: upper_frame_r               # tube from the hinge (z = 0) up behind the thigh, 280 mm
    mass: 0.45                         # estimate: aluminium tube, the slot and the lock lever
    com: [0, 0, 140]
    inertia: {ixx: 2.940e-03, iyy: 2.940e-03, izz: 1.0e-4}
    pose: {xyz: [-150, 450, 76], rpy: [-90, 0, 0]}   # rough initial pose only: the seat weld places it
  - name: seat_r                      # 205 x 115 mm padded seat (thesis ch. 4.2.1), 12 mm thick
    mass: 0.2                         # estimate
    com: [0, 0, -6]
    inertia: {ixx: 2.228e-04, iyy: 7.028e-04, izz: 9.208e-04}
    meshes:                            # both seats share the seat frame (top centre at the origin)
      - file: m.stl              # curved seat (thesis study 2): R = 250 mm along, 12 mm concave across
        unit: mm
      - file: m.stl          # planar seat (thesis study 1): the same outline, flat
        unit: mm
  - name: lower_frame_r               # tube from the hinge (z = 0) down to the foot end (z = -420)
    mass: 0.45                         # estimate: tube, damper/lock, rubber foot
    com: [0, 0, -210]
    inertia: {ixx: 6.615e-03, iyy: 6.615e-03, izz: 1.0e-4}
  # ---- left leg
  - name: upper_frame_l               # tube from the hinge (z = 0) up behind the thigh, 280 mm
    mass: 0.45                         # estimate: aluminium tube, the slot and the lock lever
    com: [0, 0, 140]
    inertia: {ixx: 2.940e-03, iyy: 2.940e-03, izz: 1.0e-4}
    pose: {xyz: [-150, 450, -76], rpy: [-90, 0, 0]}   # rough initial pose only: the seat weld places it
  - name: seat_l                      # 205 x 115 mm padded seat (thesis ch. 4.2.1), 12 mm thick
    mass: 0.2                         # estimate
    com: [0, 0, -6]
    inertia: {ixx: 2.228e-04, iyy: 7.028e-04, izz: 9.208e-04}
    meshes:                            # both seats share the seat frame (top centre at the origin)
      - file: m.stl              # curved seat (thesis study 2): R = 250 mm along, 12 mm concave across
        unit: mm
      - file: m.stl          # planar seat (thesis study 1): the same outline, flat
        unit: mm
  - name: lower_frame_l               # tube from the hinge (z = 0) down to the foot end (z = -420)
    mass: 0.45                         # estimate: tube, damper/lock, rubber foot
    com: [0, 0, -210]
    inertia: {ixx: 6.615e-03, iyy: 6.615e-03, izz: 1.0e-4}

joints:
  - name: seat_slot_r                 # the slotted seat joint, locked: the seat 191.1936 mm up the tube
    type: prismatic                    # (the product's slot also turns the seat a little; not modelled)
    parent: upper_frame_r
    child: seat_r
    origin: {xyz: [35, 0, 0], rpy: [0, 103.9132925, 0]}   # seat top 35 mm in front of the tube, the seat
                                       # parallel to the thigh: 13.91 deg from the tube, which leans back
    axis: [-0.970660723, 0, -0.240453241]           # in the seat frame: up the tube
    limits: [150, 230]
    locked: true
    value: 191.1936
  - name: chair_knee_r                # the hinge that locks at the user's sitting height
    type: revolute
    parent: upper_frame_r
    child: lower_frame_r
    origin: {xyz: [0, 0, 0]}
    axis: [0, 1, 0]                    # positive = flexion (the foot end swings backwards), like the human knee
    limits: [0, 140]
    locked: true
    value: 107.364                       # the comfort case; every study case sets its own (rails)
  - name: seat_slot_l                 # the slotted seat joint, locked: the seat 191.1936 mm up the tube
    type: prismatic                    # (the product's slot also turns the seat a little; not modelled)
    parent: upper_frame_l
    child: seat_l
    origin: {xyz: [35, 0, 0], rpy: [0, 103.9132925, 0]}   # seat top 35 mm in front of the tube, the seat
                                       # parallel to the thigh: 13.91 deg from the tube, which leans back
    axis: [-0.970660723, 0, -0.240453241]           # in the seat frame: up the tube
    limits: [150, 230]
    locked: true
    value: 191.1936
  - name: chair_knee_l                # the hinge that locks at the user's sitting height
    type: revolute
    parent: upper_frame_l
    child: lower_frame_l
    origin: {xyz: [0, 0, 0]}
    axis: [0, 1, 0]                    # positive = flexion (the foot end swings backwards), like the human knee
    limits: [0, 140]
    locked: true
    value: 107.364                       # the comfort case; every study case sets its own (rails)

frames:
  - name: seat_centre_r               # centre of the seat's top surface (seat axes)
    segment: seat_r
    origin: {xyz: [0, 0, 0]}
  - name: seat_contact_r              # thesis study 1: on the seat's central line, 1/3 of its length from the
    segment: seat_r                   # front; x = normal (up, into the thigh), y = along the seat to the rear
    origin: {xyz: [34.1667, 0, 0], rpy: [0, -90, 90]}
  - name: foot_end_r                  # the lower frame's end at the shoe's heel, on the floor
    segment: lower_frame_r
    origin: {xyz: [0, 0, -420]}
  - name: seat_centre_l               # centre of the seat's top surface (seat axes)
    segment: seat_l
    origin: {xyz: [0, 0, 0]}
  - name: seat_contact_l              # thesis study 1: on the seat's central line, 1/3 of its length from the
    segment: seat_l                   # front; x = normal (up, into the thigh), y = along the seat to the rear
    origin: {xyz: [34.1667, 0, 0], rpy: [0, -90, 90]}
  - name: foot_end_l                  # the lower frame's end at the shoe's heel, on the floor
    segment: lower_frame_l
    origin: {xyz: [0, 0, -420]}
