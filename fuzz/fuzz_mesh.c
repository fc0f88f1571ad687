/* Fuzz the mesh reader (cadin_mesh_load over assimp). The first byte picks the format
 * (file extension), the rest is the file. Crashes inside assimp itself are out of scope
 * here (docs/reliability.md); hexi's own code around it (gather, weld, units) is not. The
 * reader runs in process (HEXI_MESH_IN_PROCESS=1): in the child process hexi uses otherwise,
 * a crash of its own code would come back as a message and the fuzzer would not see it. */
#include "cad_in/cad_in.h"
#include "fuzz_common.h"

#include <stdlib.h>

int LLVMFuzzerInitialize(int *argc, char ***argv) {
  (void)argc;
  (void)argv;
  setenv("HEXI_MESH_IN_PROCESS", "1", 1);
  return 0;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  static const char *const names[] = {"in.stl", "in.obj", "in.ply", "in.off"};
  if (size < 1) return 0;
  const char *path = fuzz_write(names[data[0] % 4], data + 1, size - 1);
  hexi_mesh *mesh = NULL;
  hexi_error err = {0};
  cadin_mesh_load(path, NULL, &mesh, &err);
  fuzz_report(&err);
  hexi_mesh_free(mesh);
  return 0;
}
