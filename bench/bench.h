/* bench.h — benchmarks that print machine-readable results and compare against a
 * baseline measured in the same run (a ratio), because absolute times on shared
 * machines are noise. Each benchmark is a function here; bench/cli/NAME.c wraps
 * it as build/bench/NAME and `hexi bench NAME` calls it. */
#ifndef HEXI_BENCH_H
#define HEXI_BENCH_H

#include <stdio.h>

#include "core/core.h"
#include "study/study.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Frames benchmark: a full cuff shell of >= 200,000 triangles sampled at 2 mm
 * along the axis and every 0.09 deg (600,000 frames), each projected onto a
 * 100,000-triangle limb cone mesh. Times are medians over the repeats. */
typedef struct bench_frames_result {
  int triangles;        /* cuff mesh triangles */
  int limb_triangles;   /* limb mesh triangles */
  int frames;           /* frames sampled (each with its human node) */
  int threads;          /* sampling threads */
  int repeat;           /* runs the medians are taken over */
  double build_s;       /* building both scenes (Embree BVH + normals), s */
  double cuff_build_s;  /* building the cuff's scene alone, s */
  double sample_s;      /* cuff frames + limb nodes, s */
  double frames_per_s;  /* frames / sample_s */
  double rays_per_s;    /* baseline: first-hit rays from the axis to the cuff, same threads, per s */
  double ratio;         /* frames_per_s / rays_per_s */
} bench_frames_result;

hexi_status bench_frames_run(int nthread, int repeat, bench_frames_result *result, hexi_error *err);

/* Print the result as one JSON object (json) or as lines for a person. */
void bench_frames_print(FILE *fp, const bench_frames_result *result, int json);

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

/* The recruitment benchmark on one given problem (`hexi solve`'s JSON, docs/solver.md), all
 * in one workspace through solver_solve_frame, the call hexi's commands make: the fast path
 * cold (solver_workspace_reset before every solve), warm (the same problem solved again
 * after a first solve, warm-started from it) and Ipopt. Times are per solve (one frame), ms;
 * medians and quartiles. */
typedef struct bench_recruit_problem_options {
  int repeat; /* cold fast solves and Ipopt solves (Ipopt at least 3); 0: as many as fit the time budget */
  int frames; /* warm fast solves; 0: as many as fit the time budget */
} bench_recruit_problem_options;

typedef struct bench_recruit_problem_result {
  const char *problem;       /* path of the problem (the caller's string) */
  int m, n, nnz;             /* equations, unknowns, stored entries of C */
  int n_unilateral;          /* unilateral unknowns (the rest are free) */
  double fast_cold_ms, fast_cold_q1_ms, fast_cold_q3_ms; /* median and quartiles, ms per solve */
  int fast_cold_repeat;      /* cold solves timed */
  int fast_cold_iter;        /* iterations of a cold solve */
  double fast_warm_ms, fast_warm_q1_ms, fast_warm_q3_ms;
  int fast_warm_frames;      /* warm solves timed */
  double fast_warm_iter;     /* mean iterations of a warm solve */
  double ipopt_ms, ipopt_q1_ms, ipopt_q3_ms;
  int ipopt_repeat;          /* Ipopt solves timed */
  int ipopt_iter;            /* iterations of an Ipopt solve */
  double ipopt_over_fast_cold, ipopt_over_fast_warm; /* ratios of the medians */
  double objective_fast, objective_ipopt; /* criterion values (cold fast solve, Ipopt) */
  double objective_rel_diff;  /* |fast - Ipopt| / |Ipopt| */
  double kkt_primal_fast, kkt_primal_ipopt; /* scaled residuals ||C f - d|| / max(1, ||d||) */
  const char *status_fast, *status_ipopt;   /* solver_status_name of the cold fast and the Ipopt solve */
  const char *method_fast;   /* method of the cold "fast" result: "ipopt" when the frame policy handed it on */
  int cold_fallback, warm_fallback; /* fast solves the frame policy handed to Ipopt (their time is counted) */
  int warm_not_optimal;      /* warm solves that did not end optimal */
} bench_recruit_problem_result;

/* Read the problem at path (HEXI_EINPUT naming the file for a missing file or bad JSON) and
 * time it as above. Without repeat or frames the counts fit a budget of about 5 s for the
 * cold solves, 3 s for the warm ones and 15 s for Ipopt (at least 3 Ipopt solves, whatever
 * they cost). Warns on stderr when the objectives differ by more than 1e-6 relative, when a
 * status is not optimal and when a fast solve fell back to Ipopt. Progress on stderr unless
 * quiet. */
hexi_status bench_recruit_problem_run(const char *path, const bench_recruit_problem_options *opt,
                                      bench_recruit_problem_result *result, hexi_error *err);

/* Print the result as one JSON object (json) or as a table a person reads. */
void bench_recruit_problem_print(FILE *fp, const bench_recruit_problem_result *result, int json);

/* ---------------------------------------------------------------- hexi bench interface
 * The contact model's cost per time frame against the kinematic-joint model's on the same study
 * (variants CM and KJ of the knee exoskeleton; without a CM, the first contact variant, CMDS), and a curved seat's whole frame and its recruitment
 * against Ipopt on the same problem (its first frame, written as hexi run --dump-problem writes
 * it). Medians of `repeat` whole runs. */
typedef struct bench_interface_options {
  const char *knee_study;   /* study with variants CM and KJ */
  const char *seat_study;   /* study with variant CM (the curved seat) */
  const char *model;        /* default model path for the studies */
  const char *tmp_dir;      /* where the seat's problem is written for the solver comparison; NULL: /tmp */
  int repeat;               /* runs of each study (median); 0: 5 */
  int seat_repeat;          /* solves of the seat problem (hexi bench recruit --problem's repeat); 0: by budget */
} bench_interface_options;

typedef struct bench_interface_result {
  const char *knee_study, *seat_study;
  char cm_variant[CADIN_LABEL_MAX], kj_variant[CADIN_LABEL_MAX]; /* the variants timed: CM (else the first contact one) and KJ */
  int knee_frames, cm_elements;
  double cm_ms_per_frame, kj_ms_per_frame, cm_over_kj;   /* ms per time frame; their ratio */
  int seat_frames, seat_elements;
  double seat_ms_per_frame;                              /* ms per time frame of the seat study */
  double seat_fast_ms, seat_fast_warm_ms, seat_ipopt_ms; /* the seat's recruitment alone, ms per solve */
  double seat_ipopt_over_fast, seat_ipopt_over_fast_warm, seat_objective_rel_diff;
} bench_interface_result;

hexi_status bench_interface_run(const bench_interface_options *opt, bench_interface_result *result, hexi_error *err);
void bench_interface_print(FILE *fp, const bench_interface_result *result, int json);

#ifdef __cplusplus
}
#endif
#endif
