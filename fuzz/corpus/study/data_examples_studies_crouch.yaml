# A static crouch holding a 5 kg toolbox in front of the chest, on gait2392 scaled
# to a 1.75 m, 70 kg subject (schema: docs/study.md). Lengths in m, angles in deg.
# gait2392 has no arms: the toolbox is a point mass fixed to the torso. The floor
# carries the subject and the toolbox, (70 + 5) kg x 9.80665 m/s^2 = 735.5 N, half
# under each heel, at a point of the calcaneus that lies under the whole-body mass
# centre in this posture (found with `hexi id` of this study: there the pelvis
# moments vanish), so the residuals at the pelvis stay near zero.
name: crouch_with_toolbox
subject: {height: 1.75, mass: 70, sex: male}
posture:
  hip_flexion_r: 40
  hip_flexion_l: 40
  knee_angle_r: -60
  knee_angle_l: -60
  ankle_angle_r: 15
  ankle_angle_l: 15
  pelvis_ty: 0.85          # m: pelvis height above the floor
  lumbar_extension: -10
loads:
  - {name: toolbox, body: torso, mass: 5, point: [0.3, 0.2, 0]}
  - {name: floor_r, body: calcn_r, force: [0, 367.749375, 0], point: [0.0054, 0, 0], frame: ground}
  - {name: floor_l, body: calcn_l, force: [0, 367.749375, 0], point: [0.0054, 0, 0], frame: ground}
recruitment:
  solver: fast
  criterion: poly:3
  actuator_strength: 100   # N m
  residuals: {force: 10, moment: 10, body: pelvis}
