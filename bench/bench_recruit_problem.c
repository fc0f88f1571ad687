/* The recruitment benchmark on one given problem: the fast path cold and warm against Ipopt,
 * in one process and one workspace, through the frame policy hexi's commands use. */
#include "bench/bench.h"
#include "bench/bench_internal.h"
#include "solver/solver.h"

#include <cjson/cJSON.h>
#include <stdlib.h>
#include <string.h>

/* Time budgets when the counts are not given, s, and the bounds of the counts. */
#define BUDGET_COLD_S 5.0
#define BUDGET_WARM_S 3.0
#define BUDGET_IPOPT_S 15.0
#define COLD_MIN 5
#define COLD_MAX 200
#define WARM_MIN 5
#define WARM_MAX 1000
#define IPOPT_MIN 3
#define IPOPT_MAX 20
#define OBJECTIVE_REL_TOL 1e-6 /* fast and Ipopt agree within this, relative */

/* How many solves of t_ms each fit budget_s, within [lo, hi]. */
static int fit_count(double budget_s, double t_ms, int lo, int hi) {
  double k = t_ms > 0 ? 1e3 * budget_s / t_ms : hi;
  return k < lo ? lo : (k > hi ? hi : (int)k);
}

/* Median and quartiles of t[0..k) (sorted in place), ms. */
static void summarise(double *t, int k, double *median, double *q1, double *q3) {
  *median = bench_median(t, k);
  *q1 = bench_quantile(t, k, 0.25);
  *q3 = bench_quantile(t, k, 0.75);
}

/* One solve through the frame policy, timed; *ms its wall time. */
static hexi_status timed_solve(const solver_problem *p, const solver_options *so, solver_workspace *ws,
                               solver_result *res, int *fell_back, double *ms, hexi_error *err) {
  *fell_back = 0;
  double t0 = hexi_now();
  hexi_status st = solver_solve_frame(p, so, ws, res, fell_back, err);
  *ms = 1e3 * (hexi_now() - t0);
  return st;
}

hexi_status bench_recruit_problem_run(const char *path, const bench_recruit_problem_options *opt_in,
                                      bench_recruit_problem_result *r, hexi_error *err) {
  bench_recruit_problem_options opt = {0, 0};
  if (opt_in) opt = *opt_in;
  memset(r, 0, sizeof *r);
  r->problem = path;
  solver_problem *p = NULL;
  hexi_status st = solver_problem_read_json(path, &p, err);
  if (st) return st;
  r->m = p->m;
  r->n = p->n;
  r->nnz = p->col_start[p->n];
  for (int i = 0; i < p->n; i++) r->n_unilateral += p->kind[i] == SOLVER_UNILATERAL;
  int cap = COLD_MAX > WARM_MAX ? COLD_MAX : WARM_MAX;
  if (opt.repeat > cap) cap = opt.repeat;
  if (opt.frames > cap) cap = opt.frames;
  double *t = malloc(sizeof *t * (size_t)cap);
  solver_workspace *ws = t ? solver_workspace_create(p, err) : NULL;
  if (!ws) {
    free(t);
    solver_problem_destroy(p);
    if (err && err->status) return err->status;
    return hexi_fail(err, HEXI_ECOMPUTE, "out of memory for the benchmark of %s", path);
  }
  hexi_progress prog;
  hexi_progress_begin(&prog, "bench recruit", 3);
  solver_options so = solver_options_default();
  solver_result res;
  int fb = 0;

  /* fast, cold: every solve from a reset workspace; the first sizes the count */
  so.method = SOLVER_FAST;
  int k = opt.repeat > 0 ? opt.repeat : 1;
  for (int rep = 0; !st && rep < k; rep++) {
    solver_workspace_reset(ws);
    st = timed_solve(p, &so, ws, &res, &fb, &t[rep], err);
    r->cold_fallback += fb;
    if (!rep && opt.repeat <= 0) k = fit_count(BUDGET_COLD_S, t[0], COLD_MIN, COLD_MAX);
  }
  if (st) goto done;
  r->fast_cold_repeat = k;
  r->fast_cold_iter = res.iterations;
  r->objective_fast = res.objective;
  r->kkt_primal_fast = res.kkt_primal;
  r->status_fast = solver_status_name(res.status);
  r->method_fast = solver_method_name(res.method);
  summarise(t, k, &r->fast_cold_ms, &r->fast_cold_q1_ms, &r->fast_cold_q3_ms);
  hexi_progress_update(&prog, 1);

  /* fast, warm: a first solve (not timed), then the same problem again and again */
  solver_workspace_reset(ws);
  st = solver_solve_frame(p, &so, ws, &res, NULL, err);
  k = opt.frames > 0 ? opt.frames : 1;
  long iters = 0;
  for (int rep = 0; !st && rep < k; rep++) {
    st = timed_solve(p, &so, ws, &res, &fb, &t[rep], err);
    r->warm_fallback += fb;
    r->warm_not_optimal += res.status != SOLVER_OPTIMAL;
    iters += res.iterations;
    if (!rep && opt.frames <= 0) k = fit_count(BUDGET_WARM_S, t[0], WARM_MIN, WARM_MAX);
  }
  if (st) goto done;
  r->fast_warm_frames = k;
  r->fast_warm_iter = (double)iters / k;
  summarise(t, k, &r->fast_warm_ms, &r->fast_warm_q1_ms, &r->fast_warm_q3_ms);
  hexi_progress_update(&prog, 2);

  /* Ipopt: at least IPOPT_MIN solves, more when they are cheap */
  so.method = SOLVER_IPOPT;
  k = opt.repeat > IPOPT_MIN ? opt.repeat : IPOPT_MIN;
  for (int rep = 0; !st && rep < k; rep++) {
    st = timed_solve(p, &so, ws, &res, &fb, &t[rep], err);
    if (!rep && opt.repeat <= 0) k = fit_count(BUDGET_IPOPT_S, t[0], IPOPT_MIN, IPOPT_MAX);
  }
  if (st) goto done;
  r->ipopt_repeat = k;
  r->ipopt_iter = res.iterations;
  r->objective_ipopt = res.objective;
  r->kkt_primal_ipopt = res.kkt_primal;
  r->status_ipopt = solver_status_name(res.status);
  summarise(t, k, &r->ipopt_ms, &r->ipopt_q1_ms, &r->ipopt_q3_ms);
  hexi_progress_update(&prog, 3);
  hexi_progress_end(&prog);

  r->ipopt_over_fast_cold = r->ipopt_ms / r->fast_cold_ms;
  r->ipopt_over_fast_warm = r->ipopt_ms / r->fast_warm_ms;
  r->objective_rel_diff = fabs(r->objective_fast - r->objective_ipopt) / fmax(fabs(r->objective_ipopt), 1e-300);
  if (!(r->objective_rel_diff <= OBJECTIVE_REL_TOL))
    hexi_warn("%s: the fast path and Ipopt disagree: objective %.15g against %.15g (relative difference %.2e > %g)",
              path, r->objective_fast, r->objective_ipopt, r->objective_rel_diff, OBJECTIVE_REL_TOL);
  if (strcmp(r->status_fast, "optimal") || strcmp(r->status_ipopt, "optimal"))
    hexi_warn("%s: not optimal: fast path %s, Ipopt %s", path, r->status_fast, r->status_ipopt);
  if (r->cold_fallback || r->warm_fallback)
    hexi_warn("%s: the fast path did not finish %d of %d cold and %d of %d warm solves; the frame policy handed "
              "them to Ipopt, and their time is in the fast path's",
              path, r->cold_fallback, r->fast_cold_repeat, r->warm_fallback, r->fast_warm_frames);
  if (r->warm_not_optimal) hexi_warn("%s: %d warm solves did not end optimal", path, r->warm_not_optimal);
done:
  if (st) hexi_progress_end(&prog);
  solver_workspace_destroy(ws);
  solver_problem_destroy(p);
  free(t);
  return st;
}

void bench_recruit_problem_print(FILE *fp, const bench_recruit_problem_result *r, int json) {
  if (!json) {
    fprintf(fp, "%s: m = %d equations, n = %d unknowns (%d unilateral, %d free), %d entries\n", r->problem, r->m,
            r->n, r->n_unilateral, r->n - r->n_unilateral, r->nnz);
    fprintf(fp, "%-11s %12s %12s %12s %7s %11s  %s\n", "", "median [ms]", "q1 [ms]", "q3 [ms]", "solves",
            "iterations", "status");
    fprintf(fp, "%-11s %12.4g %12.4g %12.4g %7d %11d  %s (%s)\n", "fast, cold", r->fast_cold_ms, r->fast_cold_q1_ms,
            r->fast_cold_q3_ms, r->fast_cold_repeat, r->fast_cold_iter, r->status_fast, r->method_fast);
    fprintf(fp, "%-11s %12.4g %12.4g %12.4g %7d %11.2f  %d not optimal\n", "fast, warm", r->fast_warm_ms,
            r->fast_warm_q1_ms, r->fast_warm_q3_ms, r->fast_warm_frames, r->fast_warm_iter, r->warm_not_optimal);
    fprintf(fp, "%-11s %12.4g %12.4g %12.4g %7d %11d  %s\n", "Ipopt", r->ipopt_ms, r->ipopt_q1_ms, r->ipopt_q3_ms,
            r->ipopt_repeat, r->ipopt_iter, r->status_ipopt);
    fprintf(fp, "Ipopt / fast cold %.4g x, Ipopt / fast warm %.4g x (medians); fallbacks to Ipopt: %d cold, %d warm\n",
            r->ipopt_over_fast_cold, r->ipopt_over_fast_warm, r->cold_fallback, r->warm_fallback);
    fprintf(fp, "objective (dimensionless) fast %.15g, Ipopt %.15g, relative difference %.2e; KKT primal "
            "(scaled) fast %.2e, Ipopt %.2e\n",
            r->objective_fast, r->objective_ipopt, r->objective_rel_diff, r->kkt_primal_fast, r->kkt_primal_ipopt);
    return;
  }
  cJSON *o = cJSON_CreateObject();
  cJSON_AddStringToObject(o, "problem", r->problem);
  cJSON_AddNumberToObject(o, "m", r->m);
  cJSON_AddNumberToObject(o, "n", r->n);
  cJSON_AddNumberToObject(o, "nnz", r->nnz);
  cJSON_AddNumberToObject(o, "n_unilateral", r->n_unilateral);
  cJSON_AddNumberToObject(o, "fast_cold_ms", r->fast_cold_ms);
  cJSON_AddNumberToObject(o, "fast_cold_q1_ms", r->fast_cold_q1_ms);
  cJSON_AddNumberToObject(o, "fast_cold_q3_ms", r->fast_cold_q3_ms);
  cJSON_AddNumberToObject(o, "fast_cold_repeat", r->fast_cold_repeat);
  cJSON_AddNumberToObject(o, "fast_cold_iter", r->fast_cold_iter);
  cJSON_AddNumberToObject(o, "fast_warm_ms", r->fast_warm_ms);
  cJSON_AddNumberToObject(o, "fast_warm_q1_ms", r->fast_warm_q1_ms);
  cJSON_AddNumberToObject(o, "fast_warm_q3_ms", r->fast_warm_q3_ms);
  cJSON_AddNumberToObject(o, "fast_warm_frames", r->fast_warm_frames);
  cJSON_AddNumberToObject(o, "fast_warm_iter", r->fast_warm_iter);
  cJSON_AddNumberToObject(o, "ipopt_ms", r->ipopt_ms);
  cJSON_AddNumberToObject(o, "ipopt_q1_ms", r->ipopt_q1_ms);
  cJSON_AddNumberToObject(o, "ipopt_q3_ms", r->ipopt_q3_ms);
  cJSON_AddNumberToObject(o, "ipopt_repeat", r->ipopt_repeat);
  cJSON_AddNumberToObject(o, "ipopt_iter", r->ipopt_iter);
  cJSON_AddNumberToObject(o, "ipopt_over_fast_cold", r->ipopt_over_fast_cold);
  cJSON_AddNumberToObject(o, "ipopt_over_fast_warm", r->ipopt_over_fast_warm);
  cJSON_AddNumberToObject(o, "objective_fast", r->objective_fast);
  cJSON_AddNumberToObject(o, "objective_ipopt", r->objective_ipopt);
  cJSON_AddNumberToObject(o, "objective_rel_diff", r->objective_rel_diff);
  cJSON_AddNumberToObject(o, "kkt_primal_fast", r->kkt_primal_fast);
  cJSON_AddNumberToObject(o, "kkt_primal_ipopt", r->kkt_primal_ipopt);
  cJSON_AddStringToObject(o, "status_fast", r->status_fast);
  cJSON_AddStringToObject(o, "status_ipopt", r->status_ipopt);
  cJSON_AddStringToObject(o, "method_fast", r->method_fast);
  cJSON_AddNumberToObject(o, "cold_fallback", r->cold_fallback);
  cJSON_AddNumberToObject(o, "warm_fallback", r->warm_fallback);
  cJSON_AddNumberToObject(o, "warm_not_optimal", r->warm_not_optimal);
  char *text = cJSON_PrintUnformatted(o);
  if (text) fprintf(fp, "%s\n", text);
  free(text);
  cJSON_Delete(o);
}
