/* bench.h — benchmarks that print machine-readable results and compare against a
 * baseline measured in the same run (a ratio), because absolute times on shared machines
 * are noise. Each benchmark is a function here; bench/cli/NAME.c wraps it as build/bench/NAME
 * and `hexi bench NAME` calls it. */
#ifndef HEXI_BENCH_H
#define HEXI_BENCH_H

#include "core/core.h"

/* One instance of the recruitment benchmark. */
typedef struct bench_recruit_row {
  int n, m;              /* unknowns, equations */
  int nfree;             /* of which reactions */
  double ipopt_ms;       /* Ipopt, cold, one solve of frame 0, ms */
  double fast_cold_ms;   /* fast path, cold, median over repetitions of frame 0, ms */
  double fast_warm_ms;   /* fast path, warm from the previous frame, median over the frame sequence, ms */
  double ratio;          /* ipopt_ms / fast_cold_ms */
  double obj_rel_diff;   /* |objective fast - objective Ipopt| / objective Ipopt, frame 0 */
  int ipopt_iter, fast_cold_iter; /* iterations of those solves */
  double fast_warm_iter; /* mean iterations of the warm solves */
  int warm_not_optimal;  /* warm solves that did not end optimal (should be 0) */
  int cold_fallback;     /* 1 when the cold fast solve stalled and fell back to Ipopt */
  int warm_fallback;     /* warm solves that fell back to Ipopt */
} bench_recruit_row;

typedef struct bench_recruit_options {
  int frames;      /* frames of the slowly changing sequence (default 100) */
  int cold_reps;   /* repetitions of the cold solve (default 5) */
  int max_n;       /* largest n to run (default 10000; smaller for a quick run) */
} bench_recruit_options;

/* Defaults above. */
bench_recruit_options bench_recruit_defaults(void);

/* Run the recruitment benchmark: n in {100, 1000, 4500, 10000} (up to max_n) x m in {36, 100},
 * problems shaped like hexi's (solver_example_random, reactions about m - ndof), 100 slowly
 * changing frames. Fills rows (capacity 8) and *nrow. Progress on stderr unless quiet. */
hexi_status bench_recruit_run(const bench_recruit_options *opt, bench_recruit_row *rows, int *nrow, hexi_error *err);

/* Print rows as {"instances": [{"n":..., "m":..., "ipopt_ms":..., "fast_cold_ms":...,
 * "fast_warm_ms":..., "ratio":..., "obj_rel_diff":...}, ...]} (plus iteration counts), or as a
 * table a person reads. */
void bench_recruit_print_json(FILE *fp, const bench_recruit_row *rows, int nrow);
void bench_recruit_print_table(FILE *fp, const bench_recruit_row *rows, int nrow);

#endif
