/* The recruitment benchmark: Ipopt against the fast path, cold and warm, on problems shaped
 * like hexi's. */
#include "bench/bench.h"
#include "bench/bench_internal.h"
#include "solver/solver.h"

#include <stdlib.h>
#include <string.h>

#define BENCH_SEED 20260101ULL
#define BENCH_FRAME_AMPLITUDE 0.05 /* relative change of the generating forces over the sequence */
#define BENCH_MOMENT_ARM_AMPLITUDE 0.01 /* relative change of unilateral coefficients (moment arms) */

bench_recruit_options bench_recruit_defaults(void) {
  bench_recruit_options o = {100, 5, 10000};
  return o;
}

/* Frame k of the sequence: unilateral coefficients and generating forces change smoothly
 * (phase per unknown), reactions stay (they are constant in segment-fixed frames), and
 * d = C f0 keeps every frame feasible. */
static void make_frame(solver_problem *p, const double *val0, const double *f0, int k, int frames) {
  double w = 2 * 3.14159265358979323846 * k / frames; /* one period over the sequence */
  for (int j = 0; j < p->m; j++) p->d[j] = 0;
  for (int i = 0; i < p->n; i++) {
    double ph = 0.37 * i;
    double fi = f0[i] * (1 + BENCH_FRAME_AMPLITUDE * sin(w + ph));
    double cs = p->kind[i] == SOLVER_UNILATERAL ? 1 + BENCH_MOMENT_ARM_AMPLITUDE * sin(w + 2 * ph) : 1.0;
    for (int q = p->col_start[i]; q < p->col_start[i + 1]; q++) {
      p->val[q] = val0[q] * cs;
      p->d[p->row[q]] += p->val[q] * fi;
    }
  }
}

hexi_status bench_recruit_run(const bench_recruit_options *opt_in, bench_recruit_row *rows, int *nrow,
                              hexi_error *err) {
  bench_recruit_options opt = opt_in ? *opt_in : bench_recruit_defaults();
  if (opt.frames < 2) opt.frames = 2;
  if (opt.cold_reps < 1) opt.cold_reps = 1;
  static const int ns[] = {100, 1000, 4500, 10000}, ms[] = {36, 100};
  *nrow = 0;
  hexi_progress prog;
  int total = 0;
  for (int a = 0; a < 4; a++) total += ns[a] <= opt.max_n ? 2 : 0;
  hexi_progress_begin(&prog, "bench recruit", total);
  for (int a = 0; a < 4; a++) {
    if (ns[a] > opt.max_n) continue;
    for (int b = 0; b < 2; b++) {
      int n = ns[a], m = ms[b];
      /* about one independent equation per degree of freedom remains after the reactions:
       * 12 of 36 (6 segments), 30 of 100 (about 17 segments) */
      int nfree = m == 36 ? 24 : 70;
      int nuni = n - nfree;
      int nmuscle = nuni / 10 > 30 ? nuni / 10 : (nuni < 30 ? nuni : 30);
      solver_example_shape sh = {m, nmuscle, nuni - nmuscle, nfree, 10, 6000, 0.3};
      solver_problem *p = solver_example_random(&sh, BENCH_SEED + (unsigned long long)(10 * a + b));
      if (!p) return hexi_fail(err, HEXI_ECOMPUTE, "out of memory for a benchmark problem");
      int nnz = p->col_start[p->n];
      double *val0 = malloc(sizeof(double) * (size_t)nnz), *f0 = malloc(sizeof(double) * (size_t)n);
      double *times = malloc(sizeof(double) * (size_t)(opt.frames + opt.cold_reps));
      solver_workspace *ws = solver_workspace_create(p, err);
      if (!val0 || !f0 || !times || !ws) {
        free(val0), free(f0), free(times);
        solver_workspace_destroy(ws);
        solver_problem_destroy(p);
        return hexi_fail(err, HEXI_ECOMPUTE, "out of memory for a benchmark problem");
      }
      memcpy(val0, p->val, sizeof(double) * (size_t)nnz);
      for (int i = 0; i < n; i++)
        f0[i] = p->kind[i] == SOLVER_UNILATERAL ? p->strength[i] * 0.3 * (0.5 + 0.5 * sin(1.7 * i))
                                                : 50 * sin(2.3 * i);
      make_frame(p, val0, f0, 0, opt.frames);
      bench_recruit_row *r = &rows[(*nrow)++];
      memset(r, 0, sizeof *r);
      r->n = n;
      r->m = m;
      r->nfree = nfree;
      solver_options so = solver_options_default();
      solver_result res;
      hexi_status st = HEXI_OK;
      /* Ipopt, frame 0 */
      so.method = SOLVER_IPOPT;
      double t0 = hexi_now();
      st = solver_solve(p, &so, ws, &res, err);
      r->ipopt_ms = 1e3 * (hexi_now() - t0);
      double obj_ipopt = res.objective;
      r->ipopt_iter = res.iterations;
      /* fast, cold, frame 0 (through the frame policy: a fast solve that does not finish goes
       * to Ipopt, and is counted) */
      so.method = SOLVER_FAST;
      double obj_fast = 0;
      for (int rep = 0; !st && rep < opt.cold_reps; rep++) {
        int fell_back = 0;
        solver_workspace_reset(ws);
        t0 = hexi_now();
        st = solver_solve_frame(p, &so, ws, &res, &fell_back, err);
        times[rep] = 1e3 * (hexi_now() - t0);
        obj_fast = res.objective;
        r->fast_cold_iter = res.iterations;
        r->cold_fallback = fell_back;
      }
      if (!st) r->fast_cold_ms = bench_median(times, opt.cold_reps);
      r->ratio = r->ipopt_ms / r->fast_cold_ms;
      r->obj_rel_diff = fabs(obj_fast - obj_ipopt) / fmax(fabs(obj_ipopt), 1e-300);
      /* fast, warm, along the sequence */
      long iters = 0;
      for (int k = 1; !st && k <= opt.frames; k++) {
        int fell_back = 0;
        make_frame(p, val0, f0, k, opt.frames);
        t0 = hexi_now();
        st = solver_solve_frame(p, &so, ws, &res, &fell_back, err);
        times[k - 1] = 1e3 * (hexi_now() - t0);
        iters += res.iterations;
        r->warm_not_optimal += res.status != SOLVER_OPTIMAL;
        r->warm_fallback += fell_back;
      }
      if (!st) {
        r->fast_warm_ms = bench_median(times, opt.frames);
        r->fast_warm_iter = (double)iters / opt.frames;
      }
      free(val0);
      free(f0);
      free(times);
      solver_workspace_destroy(ws);
      solver_problem_destroy(p);
      if (st) return st;
      hexi_progress_update(&prog, *nrow);
    }
  }
  hexi_progress_end(&prog);
  return HEXI_OK;
}

void bench_recruit_print_json(FILE *fp, const bench_recruit_row *rows, int nrow) {
  fprintf(fp, "{\"instances\": [\n");
  for (int k = 0; k < nrow; k++) {
    const bench_recruit_row *r = &rows[k];
    fprintf(fp,
            "  {\"n\": %d, \"m\": %d, \"nfree\": %d, \"ipopt_ms\": %.4g, \"fast_cold_ms\": %.4g, \"fast_warm_ms\": %.4g, "
            "\"ratio\": %.4g, \"obj_rel_diff\": %.3g, \"ipopt_iter\": %d, \"fast_cold_iter\": %d, "
            "\"fast_warm_iter\": %.3g, \"warm_not_optimal\": %d, \"cold_fallback\": %d, \"warm_fallback\": %d}%s\n",
            r->n, r->m, r->nfree, r->ipopt_ms, r->fast_cold_ms, r->fast_warm_ms, r->ratio, r->obj_rel_diff,
            r->ipopt_iter, r->fast_cold_iter, r->fast_warm_iter, r->warm_not_optimal, r->cold_fallback,
            r->warm_fallback, k + 1 < nrow ? "," : "");
  }
  fprintf(fp, "]}\n");
}

void bench_recruit_print_table(FILE *fp, const bench_recruit_row *rows, int nrow) {
  fprintf(fp, "%7s %4s %5s %11s %15s %15s %9s %12s %10s %9s\n", "n", "m", "free", "ipopt [ms]", "fast cold [ms]",
          "fast warm [ms]", "ratio", "obj rel diff", "warm iter", "fallback");
  for (int k = 0; k < nrow; k++) {
    const bench_recruit_row *r = &rows[k];
    fprintf(fp, "%7d %4d %5d %11.2f %15.3f %15.3f %9.0f %12.2e %10.2f %5s/%-3d\n", r->n, r->m, r->nfree, r->ipopt_ms,
            r->fast_cold_ms, r->fast_warm_ms, r->ratio, r->obj_rel_diff, r->fast_warm_iter,
            r->cold_fallback ? "cold" : "-", r->warm_fallback);
  }
}
