# The bundled synthetic squat with the knee exoskeleton of exo.yaml on the
# right leg (schema: docs/study.md). The exoskeleton is placed on the human at every frame
# of the motion, on the filtered human coordinates, with the rates of its placement.
# Unscaled gait2392 (no subject:). Lengths in m, angles in deg.
name: squat_with_knee_exo
motion:
  file: motion.mot
  external_loads: loads.xml
  lowpass: 6
exoskeleton:
  file: exo.yaml
  placement: attached
  attachments:
    - {name: thigh_strap, frame: thigh_cuff_centre, body: femur_r, xyz: [0.08, -0.05, 0], rpy: [-90, 0, 0]}
    - {name: shank_strap, frame: shank_cuff_centre, body: tibia_r, xyz: [0.065, -0.185, 0], rpy: [-90, 0, 0],
       constrain: [tx, ty]}
