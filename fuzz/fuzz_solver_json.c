/* Fuzz the solver problem reader (solver_problem_read_json, cJSON). */
#include "fuzz_common.h"
#include "solver/solver.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  const char *path = fuzz_write("problem.json", data, size);
  solver_problem *prob = NULL;
  hexi_error err = {0};
  solver_problem_read_json(path, &prob, &err);
  fuzz_report(&err);
  solver_problem_destroy(prob);
  return 0;
}
