/* Fuzz the OpenSim model reader through its memory entry (cadin_osim_read_memory). */
#include "cad_in/cad_in.h"
#include "fuzz_common.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  static int once;
  if (!once) {
    hexi_log_set_quiet(1);
    once = 1;
  }
  cadin_osim_model *model = NULL;
  hexi_error err = {0};
  cadin_osim_read_memory((const char *)data, size, "fuzz.osim", &model, &err);
  fuzz_report(&err);
  cadin_osim_free(model);
  return 0;
}
