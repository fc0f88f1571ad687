/* build/bench/recruit [--json] [--max-n N] [--frames K]: the recruitment benchmark. */
#include "bench/bench.h"

#include <stdlib.h>
#include <string.h>

int main(int argc, char **argv) {
  bench_recruit_options opt = bench_recruit_defaults();
  int json = 0;
  for (int i = 1; i < argc; i++) {
    if (!strcmp(argv[i], "--json")) json = 1;
    else if (!strcmp(argv[i], "--quiet")) hexi_log_set_quiet(1);
    else if (!strcmp(argv[i], "--max-n") && i + 1 < argc) opt.max_n = atoi(argv[++i]);
    else if (!strcmp(argv[i], "--frames") && i + 1 < argc) opt.frames = atoi(argv[++i]);
    else {
      fprintf(stderr, "usage: recruit [--json] [--max-n N] [--frames K] [--quiet]\n");
      return 2;
    }
  }
  bench_recruit_row rows[8];
  int nrow = 0;
  hexi_error err;
  hexi_error_clear(&err);
  if (bench_recruit_run(&opt, rows, &nrow, &err)) {
    fprintf(stderr, "recruit: %s\n", err.msg);
    return err.status;
  }
  if (json) bench_recruit_print_json(stdout, rows, nrow);
  else bench_recruit_print_table(stdout, rows, nrow);
  return 0;
}
