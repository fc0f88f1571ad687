# The static crouch of crouch.yaml with the knee exoskeleton of exo.yaml
# on the right leg, tied to the thigh and the shank (schema: docs/study.md).
# Lengths in m, angles in deg. The exoskeleton's frames have z along the leg
# (proximal), x forward, y to the left; gait2392's femur and tibia have y up,
# x forward, z to the right: rpy [-90, 0, 0] turns one into the other.
name: crouch_with_knee_exo
subject: {height: 1.75, mass: 70, sex: male}
posture:
  hip_flexion_r: 40
  hip_flexion_l: 40
  knee_angle_r: -60
  knee_angle_l: -60
  ankle_angle_r: 15
  ankle_angle_l: 15
  pelvis_ty: 0.85
  lumbar_extension: -10
loads:
  - {name: toolbox, body: torso, mass: 5, point: [0.3, 0.2, 0]}
  # the floor carries subject, toolbox and exoskeleton: (70 + 5 + 1.9) kg x g
  - {name: floor_r, body: calcn_r, force: [0, 377.0656925, 0], point: [0.0054, 0, 0], frame: ground}
  - {name: floor_l, body: calcn_l, force: [0, 377.0656925, 0], point: [0.0054, 0, 0], frame: ground}
exoskeleton:
  file: exo.yaml
  placement: attached
  rails: {shank_rail: 0.025}       # m (the study's length_unit): the shank cuff 25 mm down the rail
  attachments:
    - name: thigh_strap
      frame: thigh_cuff_centre
      body: femur_r
      xyz: [0.08, -0.05, 0]
      rpy: [-90, 0, 0]
    - name: shank_strap
      frame: shank_cuff_centre
      body: tibia_r
      xyz: [0.065, -0.185, 0]
      rpy: [-90, 0, 0]
      constrain: [tx, ty]          # the strap holds the shank forward-back and sideways; it slides along the leg
recruitment:
  solver: fast
  criterion: poly:3
  residuals: {force: 10, moment: 10, body: pelvis}
