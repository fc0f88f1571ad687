/* build/bench/recruit [--json] [--max-n N] [--frames K] [--repeat N] [--problem FILE.json]:
 * the recruitment benchmark (the same as `hexi bench recruit`). */
#include "bench/bench.h"

#include <stdlib.h>
#include <string.h>

int main(int argc, char **argv) {
  bench_recruit_options opt = bench_recruit_defaults();
  bench_recruit_problem_options po = {0, 0};
  const char *problem = NULL;
  int json = 0;
  for (int i = 1; i < argc; i++) {
    if (!strcmp(argv[i], "--json")) json = 1;
    else if (!strcmp(argv[i], "--quiet")) hexi_log_set_quiet(1);
    else if (!strcmp(argv[i], "--max-n") && i + 1 < argc) opt.max_n = atoi(argv[++i]);
    else if (!strcmp(argv[i], "--frames") && i + 1 < argc) opt.frames = po.frames = atoi(argv[++i]);
    else if (!strcmp(argv[i], "--repeat") && i + 1 < argc) opt.cold_reps = po.repeat = atoi(argv[++i]);
    else if (!strcmp(argv[i], "--problem") && i + 1 < argc) problem = argv[++i];
    else {
      fprintf(stderr, "usage: recruit [--json] [--max-n N] [--frames K] [--repeat N] [--problem FILE.json] [--quiet]\n");
      return 2;
    }
  }
  hexi_error err;
  hexi_error_clear(&err);
  if (problem) {
    bench_recruit_problem_result r;
    if (bench_recruit_problem_run(problem, &po, &r, &err)) {
      fprintf(stderr, "recruit: %s\n", err.msg);
      return err.status;
    }
    bench_recruit_problem_print(stdout, &r, json);
    return 0;
  }
  bench_recruit_row rows[8];
  int nrow = 0;
  if (bench_recruit_run(&opt, rows, &nrow, &err)) {
    fprintf(stderr, "recruit: %s\n", err.msg);
    return err.status;
  }
  if (json) bench_recruit_print_json(stdout, rows, nrow);
  else bench_recruit_print_table(stdout, rows, nrow);
  return 0;
}
