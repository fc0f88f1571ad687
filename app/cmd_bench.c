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
  int json = 0, repeat = 0, seen_frames = 0, seen_max_n = 0, seen_repeat = 0;
  const char *problem = NULL;
  const cli_opt opts[] = {
      CLI_OPT_JSON(&json, "print one JSON object instead of a table"),
      {"problem", CLI_STRING, &problem, 0, "FILE.json", NULL, NULL,
       "time this problem (hexi solve's JSON) instead of the synthetic ones: fast cold, fast warm, Ipopt"},
      {"max-n", CLI_INT, &bo.max_n, 0, "N", NULL, "10000", "largest number of unknowns to run (synthetic problems)",
       &seen_max_n},
      {"frames", CLI_INT, &bo.frames, 0, "K", NULL, "100 (--problem: as fit 3 s)",
       "frames of the warm-start sequence (with --problem: warm solves of the problem)", &seen_frames},
      {"repeat", CLI_INT, &repeat, 0, "N", NULL, "5 (--problem: as fit 5 s, Ipopt 15 s)",
       "cold solves, medians over them (with --problem also the Ipopt solves, at least 3)", &seen_repeat},
      {0}};
  const char *pos[1];
  int npos;
  int rc = cli_parse("bench recruit", "[--json] [--problem FILE.json] [options]",
                     "Time the recruitment solver: Ipopt against the fast path cold and warm on problems shaped like\n"
                     "hexi's (n = 100, 1000, 4500, 10000 unknowns; m = 36, 100 equations); the ratio is the point.\n"
                     "With --problem, on that problem alone: the fast path cold (reset before every solve), warm (the\n"
                     "same problem again after a first solve) and Ipopt, medians and quartiles in ms per solve;\n"
                     "a warning when the objectives differ by more than 1e-6 relative. Exit 2 on bad input.",
                     opts, argc, argv, pos, 0, 0, &npos);
  if (rc) return rc < 0 ? 0 : rc;
  if ((seen_frames && bo.frames < 1) || (seen_repeat && repeat < 1)) {
    fprintf(stderr, "hexi bench recruit: --frames and --repeat must be >= 1; see 'hexi bench recruit --help'\n");
    return 2;
  }
  if (seen_max_n && !problem && bo.max_n < 100) {
    fprintf(stderr, "hexi bench recruit: --max-n must be >= 100, the smallest problem's n (got %d); see 'hexi bench "
            "recruit --help'\n", bo.max_n);
    return 2;
  }
  hexi_error err;
  hexi_error_clear(&err);
  if (problem) {
    if (seen_max_n) {
      fprintf(stderr, "hexi bench recruit: --max-n does not apply to --problem; see 'hexi bench recruit --help'\n");
      return 2;
    }
    bench_recruit_problem_options po = {seen_repeat ? repeat : 0, seen_frames ? bo.frames : 0};
    bench_recruit_problem_result r;
    if (bench_recruit_problem_run(problem, &po, &r, &err)) return cli_report("bench recruit", &err);
    bench_recruit_problem_print(stdout, &r, json);
    return 0;
  }
  if (seen_repeat) bo.cold_reps = repeat;
  bench_recruit_row rows[8];
  int nrow = 0;
  if (bench_recruit_run(&bo, rows, &nrow, &err)) return cli_report("bench recruit", &err);
  if (json) bench_recruit_print_json(stdout, rows, nrow);
  else bench_recruit_print_table(stdout, rows, nrow);
  return 0;
}

static int bench_interface_cmd(int argc, char **argv) {
  char knee[4096], seat[4096], model[4096];
  snprintf(knee, sizeof knee, "%s/examples/knee_exo/study.yaml", cli_data_dir());
  snprintf(seat, sizeof seat, "%s/examples/chairless_chair/curved_seat.yaml", cli_data_dir());
  cli_default_model(model, sizeof model);
  bench_interface_options bo = {knee, seat, model, NULL, 0, 0};
  int json = 0;
  const char *knee_arg = NULL, *seat_arg = NULL, *pos[1];
  int npos = 0;
  const cli_opt opts[] = {
      CLI_OPT_JSON(&json, "print one JSON object (keys cm_ms_per_frame, kj_ms_per_frame, cm_over_kj, seat_ms_per_frame, ...)"),
      {"knee", CLI_STRING, &knee_arg, 0, "STUDY", NULL, "data/examples/knee_exo/study.yaml", "study with variants CM and KJ"},
      {"seat", CLI_STRING, &seat_arg, 0, "STUDY", NULL, "data/examples/chairless_chair/curved_seat.yaml",
       "study with variant CM whose first frame is timed against Ipopt"},
      {"repeat", CLI_INT, &bo.repeat, 0, "N", NULL, "5", "whole runs of each study (medians)"},
      {"seat-repeat", CLI_INT, &bo.seat_repeat, 0, "N", NULL, "by a time budget", "solves of the seat's problem"},
      {0}};
  int rc = cli_parse("bench interface", "[--json] [--knee STUDY] [--seat STUDY]",
                     "Time the contact model (variant CM) against the kinematic-joint model (KJ) per time frame on\n"
                     "the knee exoskeleton study, and the curved seat's frame and recruitment against Ipopt on the\n"
                     "same problem. Medians; ratios in the same run.",
                     opts, argc, argv, pos, 0, 0, &npos);
  if (rc) return rc < 0 ? 0 : rc;
  if (knee_arg) bo.knee_study = knee_arg;
  if (seat_arg) bo.seat_study = seat_arg;
  if (bo.repeat < 0 || bo.seat_repeat < 0) {
    fprintf(stderr, "hexi bench interface: --repeat and --seat-repeat must be >= 1; see --help\n");
    return 2;
  }
  hexi_error err;
  hexi_error_clear(&err);
  bench_interface_result r;
  if (bench_interface_run(&bo, &r, &err)) return cli_report("bench interface", &err);
  bench_interface_print(stdout, &r, json);
  return 0;
}

static const cli_command benches[] = {
    {"interface", "the contact model against kinematic joints per frame, a curved seat against Ipopt", bench_interface_cmd},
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
