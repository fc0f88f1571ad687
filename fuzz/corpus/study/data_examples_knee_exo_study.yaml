# The stair-assist knee exoskeleton of the thesis' chapter 5, aligned.
# Schema: docs/study.md (the contact keys are those of the contact model). Written by
# scripts/make-knee-exo-example; see README.md in this folder. Lengths in m, angles in deg.
#
# Subject: a plausible adult (1.75 m, 75 kg, male), not the thesis' participant (1.83 m,
# 77.4 kg). Motion: a synthetic right-leg stance of stair ascent (motion.mot), the
# right foot on the step whose top is at y = 0.32 m; the left leg swings throughout, so
# only the single-support part, where the centre of pressure the motion needs lies under the
# right foot, is analysed (from, to). The exoskeleton is driven by its own coordinates
# (placement prescribed: motion.mot), as the thesis' CMDS drives it by its markers;
# here those are exactly the placement of the kinematic-joint constraints below, so the
# marker-driven (CMDS) and constraint-driven (CMKJDS) kinematics coincide; misaligned.yaml
# has the 2 cm misalignment.
name: stair_assist_knee_exo
subject: {height: 1.75, mass: 75, sex: male}
motion:
  file: motion.mot
  lowpass: 0          # synthetic and smooth: no filter
  from: 0.14
  to: 0.53
exoskeleton:
  file: exo.yaml
  placement: prescribed
  motion: motion.mot
  # The thesis' kinematic-joint model (ch. 5.2.4): eight constraints for the eight
  # coordinates, thigh tx ty rx, shank tx ty tz ry, foot tz. The thesis does not print the
  # axes of its Figure 15; they are read here as x forward, y to the left (medial), z along
  # the limb (the thesis reports no axial force at the thigh and a vertical force at the
  # foot): thigh = forward-backward, sideways, ab/adduction; shank = all three translations
  # and flexion; foot = vertical. H frames: femur, tibia and calcaneus frames turned by
  # rpy [-90, 0, 0] (x forward, y = -z, z = y). In KJ variants these carry the load; in CM
  # variants they place nothing here (prescribed) and carry nothing.
  attachments:
    - {name: shank_kj, frame: shank_kj, body: tibia_r, xyz: [0, -0.12, 0], rpy: [-90, 0, 0],
       constrain: [tx, ty, tz, ry]}   # on the shank cuff's axis, at its middle
    - {name: thigh_kj, frame: thigh_kj, body: femur_r, xyz: [0, -0.224825677, 0], rpy: [-90, 0, 0],
       constrain: [tx, ty, rx]}     # on the thigh cuff's axis, at its middle
    - {name: foot_kj, frame: foot_kj, body: calcn_r, xyz: [0.097415278, -0.015681267, 0], rpy: [-90, 0, 0],
       constrain: [tz]}             # centre of the foot base's top, on the sole
interfaces:
  # The author's released model (docs/METHODS.md): strength 6000 N, mu = 0.36, detection
  # +-0.06 m at every interface. Limbs in the bodies' frames (they move with the human).
  - name: thigh_cuff
    kind: cuff
    segment: e_thigh
    body: femur_r
    mesh: {file: m.stl, unit: mm, xyz: [0, 0, 0], rpy: [0, 0, 0]}
    limb: {mesh: m.stl, unit: mm, frame: body, xyz: [0, -0.144825677, 0], rpy: [-90, 0, 0]}
    sampling: {every: 15, spacing: 0.018}       # lines every 15 deg about the cuff's axis, frames 18 mm apart
    friction: 0.36
    strength: 6000
    detection: {below: 0.06, above: 0.06}
  - name: shank_cuff
    kind: cuff
    segment: e_shank
    body: tibia_r
    mesh: {file: m.stl, unit: mm, xyz: [0, 0, 0], rpy: [0, 0, 0]}
    limb: {mesh: m.stl, unit: mm, frame: body, xyz: [0, -0.06, 0], rpy: [-90, 0, 0]}
    sampling: {every: 15, spacing: 0.018}
    friction: 0.36
    strength: 6000
    detection: {below: 0.06, above: 0.06}
  - name: foot_strap
    kind: strap
    segment: e_foot
    body: calcn_r
    mesh: {file: m.stl, unit: mm, xyz: [0.05, 0, 0.042], rpy: [0, -90, 180]}
    limb: {mesh: m.stl, unit: mm, frame: body, xyz: [0.1474153, 0.0263187, 0], rpy: [90, 0, 90]}
    sampling: {every: 30, from: 15, to: 345, spacing: 0.0133}   # 6 lines x 3 = 18 frames over 180 deg
    friction: 0.36
    strength: 6000
    detection: {below: 0.06, above: 0.06}
  - name: foot_base
    kind: plane
    segment: e_foot
    body: calcn_r
    plane: {xyz: [0, 0, 0], rpy: [0, -90, -90]}   # the base's top: x = up (into the foot), y = forward
    nodes: {heel: [0.005, -0.015681, 0], toe: [0.175, -0.015681, 0], width: 0.08, rows: 5, cols: 5, up: [0, 1, 0]}   # 25 on the sole
    friction: 0.36
    strength: 6000
    detection: {below: 0.06, above: 0.06}
ground:
  # 25 nodes under the exoskeleton's foot base, on the step: the shoe stands on the base, so
  # the ground's reaction reaches the foot through the foot base and the strap (as the
  # thesis applied the measured ground reaction to the exoskeleton's foot, ch. 5.2.3). The
  # left foot is in the air in the analysed frames: no zone.
  - name: step_r
    body: e_foot
    nodes: {heel: [-0.09, 0, -0.008], toe: [0.12, 0, -0.008], width: 0.08, rows: 5, cols: 5, up: [0, 0, 1]}
    floor: {point: [0, 0.32, 0], normal: [0, 1, 0]}
    friction: 0.5
    strength: {bw_fraction: 0.4}
variants: [CMDS, KJ, KJDS, CMKJDS, IA]   # thesis Table 5 and the ideal assistance
