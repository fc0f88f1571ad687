/* Fuzz the study reader (cadin_study_read, YAML). Next to the input lie the files the seed
 * studies name (fuzz/corpus/study/ uses these names): exo.yaml, motion.mot, loads.xml with
 * grf.mot, map.csv, m.stl and the tension files; any other name is a missing file. */
#include "cad_in/cad_in.h"
#include "fuzz_common.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  static int once;
  if (!once) {
    fuzz_write_stl();
    fuzz_write_grf();
    fuzz_copy("fuzz/corpus/exo_yaml/data_examples_chairless_chair_exo.yaml", "exo.yaml");
    fuzz_copy("data/examples/knee_exo/exo_motion_aligned.mot", "motion.mot");
    fuzz_copy("fuzz/corpus/external_loads/squat_external_loads.xml", "loads.xml");
    fuzz_copy("data/examples/chairless_chair/mat_comfort.csv", "map.csv");
    fuzz_copy("data/examples/exo/knee_extension_assist.csv", "knee_extension_assist.csv");
    fuzz_copy("data/examples/knee_exo/tension.csv", "tension.csv");
    once = 1;
  }
  const char *path = fuzz_write("study.yaml", data, size);
  cadin_study *study = NULL;
  hexi_error err = {0};
  cadin_study_read(path, &study, &err);
  fuzz_report(&err);
  cadin_study_free(study);
  return 0;
}
