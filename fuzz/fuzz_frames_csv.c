/* Fuzz the frames CSV reader (cadin_frames_read_csv). */
#include "cad_in/cad_in.h"
#include "fuzz_common.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  const char *path = fuzz_write("frames.csv", data, size);
  hexi_frameset set;
  hexi_frameset_init(&set);
  hexi_error err = {0};
  cadin_frames_read_csv(path, &set, &err);
  fuzz_report(&err);
  hexi_frameset_free(&set);
  return 0;
}
