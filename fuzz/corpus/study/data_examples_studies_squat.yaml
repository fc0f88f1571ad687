# The bundled synthetic squat with its force plates, on the unscaled gait2392
# (schema: docs/study.md). `hexi id` of this study gives the same .sto as
#   hexi id --motion motion.mot --external-loads loads.xml
name: squat
motion:
  file: motion.mot
  external_loads: loads.xml
  lowpass: 6        # Hz
