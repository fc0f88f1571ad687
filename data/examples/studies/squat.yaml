# The bundled synthetic squat with its force plates, on the unscaled gait2392
# (schema: docs/study.md). `hexi id` of this study gives the same .sto as
#   hexi id --motion ../motion/squat.mot --external-loads ../motion/squat_external_loads.xml
name: squat
motion:
  file: ../motion/squat.mot
  external_loads: ../motion/squat_external_loads.xml
  lowpass: 6        # Hz
