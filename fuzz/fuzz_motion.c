/* Fuzz the OpenSim storage reader (cadin_motion_read, .mot/.sto). */
#include "cad_in/cad_in.h"
#include "fuzz_common.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  const char *path = fuzz_write("motion.mot", data, size);
  cadin_motion *motion = NULL;
  hexi_error err = {0};
  cadin_motion_read(path, &motion, &err);
  fuzz_report(&err);
  cadin_motion_free(motion);
  return 0;
}
