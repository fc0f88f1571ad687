/* Fuzz the pressure-mat CSV reader (cadin_pressure_map_read), in kPa. */
#include "cad_in/cad_in.h"
#include "fuzz_common.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  const char *path = fuzz_write("map.csv", data, size);
  cadin_pressure_grid grid = {0};
  hexi_error err = {0};
  cadin_pressure_map_read(path, 1000.0, &grid, &err);
  fuzz_report(&err);
  cadin_pressure_grid_free(&grid);
  return 0;
}
