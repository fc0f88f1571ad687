/* Fuzz the exoskeleton reader (cadin_exo_read) on a .yaml file. Mesh files it names are
 * looked up next to the input, where m.stl (a small tetrahedron)
 * and the bundled tension files exist. */
#include "cad_in/cad_in.h"
#include "fuzz_common.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  static int once;
  if (!once) {
    fuzz_write_stl();
    fuzz_copy("data/examples/exo/knee_extension_assist.csv", "knee_extension_assist.csv");
    fuzz_copy("data/examples/knee_exo/tension.csv", "tension.csv");
    once = 1;
  }
  return fuzz_exo_read("exo.yaml", data, size);
}
