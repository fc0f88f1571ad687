/* Fuzz the ExternalLoads XML reader (cadin_external_loads_read). A fixed data file
 * (grf.mot, two force plates) lies next to the input, so that XML naming
 * it reaches the column checks; other names are missing files. */
#include "cad_in/cad_in.h"
#include "fuzz_common.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  static int once;
  if (!once) {
    fuzz_write_grf();
    once = 1;
  }
  const char *path = fuzz_write("loads.xml", data, size);
  cadin_external_loads *loads = NULL;
  hexi_error err = {0};
  cadin_external_loads_read(path, &loads, &err);
  fuzz_report(&err);
  cadin_external_loads_free(loads);
  return 0;
}
