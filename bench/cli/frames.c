/* build/bench/frames [--json] [--threads N] [--repeat N]: the frames benchmark
 * (the same as `hexi bench frames`). */
#include <stdlib.h>
#include <string.h>

#include "bench/bench.h"

int main(int argc, char **argv) {
  int json = 0, threads = 2, repeat = 3;
  for (int i = 1; i < argc; i++) {
    if (!strcmp(argv[i], "--json"))
      json = 1;
    else if (!strcmp(argv[i], "--threads") && i + 1 < argc)
      threads = atoi(argv[++i]);
    else if (!strcmp(argv[i], "--repeat") && i + 1 < argc)
      repeat = atoi(argv[++i]);
    else {
      fprintf(stderr, "usage: frames [--json] [--threads N (2)] [--repeat N (3)]\n");
      return 2;
    }
  }
  hexi_error err;
  hexi_error_clear(&err);
  bench_frames_result r;
  if (bench_frames_run(threads, repeat, &r, &err)) {
    fprintf(stderr, "frames: error: %s\n", err.msg);
    return err.status;
  }
  bench_frames_print(stdout, &r, json);
  return 0;
}
