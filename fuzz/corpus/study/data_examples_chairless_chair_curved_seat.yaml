# Thesis study 2 (ch. 4): the Chairless Chair's seat as a curved surface
# Schema: docs/study.md (the contact keys are those of the contact model). Written by
# scripts/make-chair-example; see README.md in this folder. Lengths in m, angles in deg.
#
# Subject: the thesis' (ch. 3.2.2): male, 1.63 m, 73.8 kg; gait2392 scaled by the
# length-mass-fat law. gait2392 has no arms (its torso includes them): the thesis'
# three postures are represented by the lumbar coordinates only (the torso leans forward
# more to reach with the arms raised, bends and turns to the right to reach to the right);
# the study schema has no per-case loads, so the arms' own load cannot be added per case.
# The legs and the chair change with the sitting height only (thesis ch. 3.2.4: the three
# postures share the lower limbs), pelvis_ty puts the heels on the floor y = 0, and the
# chair's locked hinge (rails) puts its feet on the floor 3-6 cm behind the heels (the seat
# slot stays where exo.yaml has it).
# This file: 40 x 20 virtual force plates per seat, switched by a pressure map.
name: chairless_chair_curved_seat
subject: {height: 1.63, mass: 73.8, sex: male}
posture: {pelvis_tilt: -20, pelvis_tx: 0, pelvis_tz: 0}   # the pelvis leans 20 deg forward in every case
exoskeleton:
  file: exo.yaml
  placement: attached
  # The seat is held on the thigh where it lies, by a weld at the frame of thesis study 1's
  # contact zone: femur frame x forward, y up the femur; the seat's top 62 mm behind the
  # femur's axis, its centre 180 mm below the hip, the frame 1/3 of the seat from its front.
  # In KJ this weld carries the load (six free reactions, thesis model 2); in CM it only
  # places the chair. The chair is placed by the weld alone (six constraints, six
  # coordinates a leg). The foot ends are not tied to the shoes: the product's coupling at
  # the heel is flexible, and a cost-free reaction there would brace the knee and ankle in KJ.
  attachments:
    - {name: seat_weld_r, frame: seat_contact_r, body: femur_r, xyz: [-0.062, -0.2141667, 0], rpy: [0, 0, 0],
       constrain: [tx, ty, tz, rx, ry, rz]}
    - {name: seat_weld_l, frame: seat_contact_l, body: femur_l, xyz: [-0.062, -0.2141667, 0], rpy: [0, 0, 0],
       constrain: [tx, ty, tz, rx, ry, rz]}
interfaces:
  # 40 x 20 = 800 frames per seat (thesis ch. 4.2.2: one per pressure-mat cell), rows from the
  # front, on m.stl placed in the seat frame (identity). The thigh is m.stl,
  # given in the seat's frame at the first case's pose (frame: segment): its hip end 180 mm
  # behind the seat centre (the mesh is made with it at 200 mm; xyz moves it 20 mm forward).
  # Strength eq. 16: s0 = 9 N, no gradient (c1 = c2 = 1), the optimum of thesis ch. 4.3.1;
  # c1 = 0.8, c2 = 1.2 moved the centre of pressure closest to the measured one.
  # The pressure map (synthetic, see README.md) switches off the cells that read zero. The
  # schema takes one map per interface, not per case: the comfort seat's map serves all
  # three heights here (the thesis had one map per height). The left seat uses the right
  # seat's map mirrored across (as the thesis did, ch. 4.2.1).
  # The sampling has no cell size: the grid spreads over the whole seat (5.1 x 5.75 mm cells),
  # where the mat's 5.1 x 5.1 mm cells cover 20.4 x 10.2 cm centred on it; a frames CSV from
  # `hexi frames m.stl --seat --grid 40x20 --cell 0.0051,0.0051` (frames: key) gives
  # the mat's cells exactly.
  - name: seat_r
    kind: seat
    segment: seat_r
    body: femur_r
    mesh: {file: m.stl, unit: mm, xyz: [0, 0, 0], rpy: [0, 0, 0]}
    limb: {mesh: m.stl, unit: mm, frame: segment, xyz: [0.02, 0, 0], rpy: [0, 0, 0]}
    sampling: {grid: 40x20}
    friction: 0.5
    strength: {s0: 9, c1: 1, c2: 1}
    pressure_map: {file: map.csv, threshold: 0, unit: kPa, flip_rows: false, flip_columns: false}
  - name: seat_l
    kind: seat
    segment: seat_l
    body: femur_l
    mesh: {file: m.stl, unit: mm, xyz: [0, 0, 0], rpy: [0, 0, 0]}
    limb: {mesh: m.stl, unit: mm, frame: segment, xyz: [0.02, 0, 0], rpy: [0, 0, 0]}
    sampling: {grid: 40x20}
    friction: 0.5
    strength: {s0: 9, c1: 1, c2: 1}
    pressure_map: {file: map.csv, threshold: 0, unit: kPa, flip_rows: false, flip_columns: true}
ground:
  # 25 nodes under each foot (thesis ch. 3.2.3): a 5 x 5 box in the calcaneus frame from the
  # heel (the calcn origin) to the metatarsophalangeal joint (toes origin, 0.1619 m ahead), on the
  # sole 0.01461 m below the calcn origin (its height above the floor at gait2392's default pose)
  - name: floor_foot_r
    body: calcn_r
    nodes: {heel: [0, -0.014606, 0], toe: [0.161913, -0.014606, 0], width: 0.08, rows: 5, cols: 5, up: [0, 1, 0]}
    floor: {point: [0, 0, 0], normal: [0, 1, 0]}
    friction: 0.5
    strength: {bw_fraction: 0.4}
  - name: floor_foot_l
    body: calcn_l
    nodes: {heel: [0, -0.014606, 0], toe: [0.161913, -0.014606, 0], width: 0.08, rows: 5, cols: 5, up: [0, 1, 0]}
    floor: {point: [0, 0, 0], normal: [0, 1, 0]}
    friction: 0.5
    strength: {bw_fraction: 0.4}
  # 11 nodes under each chair foot (thesis ch. 3.2.3): a line across the rubber foot at the
  # lower frame's end (lower frame axes: y to the left, so the line stays level at any lock angle)
  - name: floor_chair_r
    body: lower_frame_r
    nodes: {from: [0, -0.02, -0.42], to: [0, 0.02, -0.42], count: 11}
    floor: {point: [0, 0, 0], normal: [0, 1, 0]}
    friction: 0.5
    strength: {bw_fraction: 0.4}
  - name: floor_chair_l
    body: lower_frame_l
    nodes: {from: [0, -0.02, -0.42], to: [0, 0.02, -0.42], count: 11}
    floor: {point: [0, 0, 0], normal: [0, 1, 0]}
    friction: 0.5
    strength: {bw_fraction: 0.4}
variants: [CM, KJ]      # the thesis ran only the contact model in study 2; KJ for comparison
cases:
  - name: low_working                # low seat, working at elbow height
    posture: {hip_flexion_r: 95, knee_angle_r: -100, ankle_angle_r: 25, hip_flexion_l: 95, knee_angle_l: -100, ankle_angle_l: 25, lumbar_extension: -10, pelvis_ty: 0.53519339}
    rails: {chair_knee_r: 121.02426, chair_knee_l: 121.02426}
  - name: low_reaching                # low seat, reaching with arms raised
    posture: {hip_flexion_r: 95, knee_angle_r: -100, ankle_angle_r: 25, hip_flexion_l: 95, knee_angle_l: -100, ankle_angle_l: 25, lumbar_extension: -25, pelvis_ty: 0.53519339}
    rails: {chair_knee_r: 121.02426, chair_knee_l: 121.02426}
  - name: low_lateral                # low seat, lateral reaching to the right
    posture: {hip_flexion_r: 95, knee_angle_r: -100, ankle_angle_r: 25, hip_flexion_l: 95, knee_angle_l: -100, ankle_angle_l: 25, lumbar_extension: -10, lumbar_bending: 20, lumbar_rotation: -15, pelvis_ty: 0.53519339}
    rails: {chair_knee_r: 121.02426, chair_knee_l: 121.02426}
  - name: comfort_working                # comfort seat, working at elbow height
    posture: {hip_flexion_r: 85, knee_angle_r: -85, ankle_angle_r: 20, hip_flexion_l: 85, knee_angle_l: -85, ankle_angle_l: 20, lumbar_extension: -10, pelvis_ty: 0.60700168}
    rails: {chair_knee_r: 107.36363, chair_knee_l: 107.36363}
  - name: comfort_reaching                # comfort seat, reaching with arms raised
    posture: {hip_flexion_r: 85, knee_angle_r: -85, ankle_angle_r: 20, hip_flexion_l: 85, knee_angle_l: -85, ankle_angle_l: 20, lumbar_extension: -25, pelvis_ty: 0.60700168}
    rails: {chair_knee_r: 107.36363, chair_knee_l: 107.36363}
  - name: comfort_lateral                # comfort seat, lateral reaching to the right
    posture: {hip_flexion_r: 85, knee_angle_r: -85, ankle_angle_r: 20, hip_flexion_l: 85, knee_angle_l: -85, ankle_angle_l: 20, lumbar_extension: -10, lumbar_bending: 20, lumbar_rotation: -15, pelvis_ty: 0.60700168}
    rails: {chair_knee_r: 107.36363, chair_knee_l: 107.36363}
  - name: high_working                # high seat, working at elbow height
    posture: {hip_flexion_r: 75, knee_angle_r: -70, ankle_angle_r: 15, hip_flexion_l: 75, knee_angle_l: -70, ankle_angle_l: 15, lumbar_extension: -10, pelvis_ty: 0.67136361}
    rails: {chair_knee_r: 93.62482, chair_knee_l: 93.62482}
  - name: high_reaching                # high seat, reaching with arms raised
    posture: {hip_flexion_r: 75, knee_angle_r: -70, ankle_angle_r: 15, hip_flexion_l: 75, knee_angle_l: -70, ankle_angle_l: 15, lumbar_extension: -25, pelvis_ty: 0.67136361}
    rails: {chair_knee_r: 93.62482, chair_knee_l: 93.62482}
  - name: high_lateral                # high seat, lateral reaching to the right
    posture: {hip_flexion_r: 75, knee_angle_r: -70, ankle_angle_r: 15, hip_flexion_l: 75, knee_angle_l: -70, ankle_angle_l: 15, lumbar_extension: -10, lumbar_bending: 20, lumbar_rotation: -15, pelvis_ty: 0.67136361}
    rails: {chair_knee_r: 93.62482, chair_knee_l: 93.62482}
