/* Fuzz the exoskeleton reader (cadin_exo_read) on a .any file. Mesh files it names are
 * looked up next to the input, where only m.stl (a small tetrahedron) exists. */
#include "cad_in/cad_in.h"
#include "fuzz_common.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  static int once;
  if (!once) {
    fuzz_write_stl();
    once = 1;
  }
  return fuzz_exo_read("exo.any", data, size);
}
