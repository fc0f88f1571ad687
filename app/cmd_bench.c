/* hexi bench NAME [options]: run a benchmark from bench/ (a small dispatcher). */
#include <string.h>

#include "app/cli.h"
#include "bench/bench.h"

static int bench_frames_cmd(int argc, char **argv) {
  int json = 0, threads = 2, repeat = 3;
  const cli_opt opts[] = {
      CLI_OPT_JSON(&json, "print one JSON object instead of a table"),
      CLI_OPT_THREADS(&threads, "2"),
      {"repeat", CLI_INT, &repeat, 0, "N", NULL, "3", "runs; times are medians"},
      {0}};
  const char *pos[1];
  int npos;
  int rc = cli_parse("bench frames", "[--json]",
                     "Sample a 204,000-triangle cuff at 2 mm (600,000 frames) with projection onto a limb mesh;\n"
                     "report the build time, frames per second and the raw ray rate of the same run.",
                     opts, argc, argv, pos, 0, 0, &npos);
  if (rc) return rc < 0 ? 0 : rc;
  hexi_error err;
  hexi_error_clear(&err);
  bench_frames_result r;
  if (bench_frames_run(threads, repeat, &r, &err)) return cli_report("bench frames", &err);
  bench_frames_print(stdout, &r, json);
  return 0;
}

static int bench_recruit_cmd(int argc, char **argv) {
  bench_recruit_options bo = bench_recruit_defaults();
  int json = 0;
  const cli_opt opts[] = {
      CLI_OPT_JSON(&json, "print one JSON object instead of a table"),
      {"max-n", CLI_INT, &bo.max_n, 0, "N", NULL, "10000", "largest number of unknowns to run"},
      {"frames", CLI_INT, &bo.frames, 0, "K", NULL, "100", "frames of the warm-start sequence"},
      {0}};
  const char *pos[1];
  int npos;
  int rc = cli_parse("bench recruit", "[--json] [options]",
                     "Time the recruitment solver: Ipopt against the fast path cold and warm on problems shaped like\n"
                     "hexi's (n = 100, 1000, 4500, 10000 unknowns; m = 36, 100 equations); the ratio is the point.",
                     opts, argc, argv, pos, 0, 0, &npos);
  if (rc) return rc < 0 ? 0 : rc;
  bench_recruit_row rows[8];
  int nrow = 0;
  hexi_error err;
  hexi_error_clear(&err);
  if (bench_recruit_run(&bo, rows, &nrow, &err)) return cli_report("bench recruit", &err);
  if (json) bench_recruit_print_json(stdout, rows, nrow);
  else bench_recruit_print_table(stdout, rows, nrow);
  return 0;
}

static const cli_command benches[] = {
    {"frames", "contact frames on a 200,000-triangle cuff with limb projection", bench_frames_cmd},
    {"recruit", "the recruitment solver: Ipopt against the fast path, cold and warm", bench_recruit_cmd},
};

int cmd_bench(int argc, char **argv) {
  int n = (int)(sizeof benches / sizeof benches[0]);
  if (argc >= 2 && strcmp(argv[1], "--help") && strcmp(argv[1], "-h")) {
    for (int i = 0; i < n; i++)
      if (!strcmp(argv[1], benches[i].name)) return benches[i].run(argc - 1, argv + 1);
    fprintf(stderr, "hexi bench: unknown benchmark '%s'; 'hexi bench --help' lists them\n", argv[1]);
    return 2;
  }
  FILE *fp = argc >= 2 ? stdout : stderr;
  fprintf(fp, "usage: hexi bench NAME [options]\n\nbenchmarks:\n");
  for (int i = 0; i < n; i++) fprintf(fp, "  %-12s %s\n", benches[i].name, benches[i].summary);
  return argc >= 2 ? 0 : 2;
}
