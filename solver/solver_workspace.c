/* Workspaces, the solve of one method, and the frame policy (which method follows which):
 * solver_solve runs the method asked for; solver_solve_frame is the one place that decides
 * what happens when the fast path does not finish. Both fill the KKT residuals the same way
 * for every method. */
#include "solver/solver_internal.h"

#include <stdlib.h>
#include <string.h>

void dgeqp3_(const int *m, const int *n, double *a, const int *lda, int *jpvt, double *tau, double *work,
             const int *lwork, int *info);
void dorgqr_(const int *m, const int *n, const int *k, double *a, const int *lda, const double *tau, double *work,
             const int *lwork, int *info);

void solver_workspace_destroy(solver_workspace *ws) {
  if (!ws) return;
  solver_ipopt_state_destroy(ws->ipopt);
  solver_lp_state_destroy(ws->lp);
  hexi_arena_destroy(ws->arena);
  free(ws);
}

/* count doubles or ints from the workspace's arena a (zeroed; count 0 gives a valid pointer) */
#define WS_DOUBLES(count) hexi_arena_alloc(a, (size_t)(count), sizeof(double))
#define WS_INTS(count) hexi_arena_alloc(a, (size_t)(count), sizeof(int))

solver_workspace *solver_workspace_create(const solver_problem *prob, hexi_error *err) {
  if (!prob) {
    hexi_fail(err, HEXI_EINPUT, "a workspace needs a problem");
    return NULL;
  }
  if (solver_problem_check_pattern(prob, err)) return NULL;
  int m = prob->m, n = prob->n, nnz = prob->col_start[n];
  struct solver_colkey *keys = malloc(sizeof *keys * (size_t)(n ? n : 1)); /* scratch of the pattern analysis */
  unsigned char *hmark = malloc((size_t)m * m + 1);
  solver_workspace *ws = calloc(1, sizeof *ws);
  hexi_arena *a = ws ? hexi_arena_create(0) : NULL;
  if (!keys || !hmark || !a) goto oom;
  ws->arena = a;
  ws->m = m;
  ws->n = n;
  ws->nnz = nnz;
  int nfree = 0;
  for (int i = 0; i < n; i++) nfree += prob->kind[i] == SOLVER_FREE && prob->col_start[i + 1] > prob->col_start[i];
  size_t mm = (size_t)m * m, mf = (size_t)m * (nfree ? nfree : 1), mp = (size_t)m * (m + SOLVER_PAD4);
  ws->pat_col_start = WS_INTS(n + 1);
  ws->pat_row = WS_INTS(nnz);
  ws->pat_kind = WS_INTS(n);
  ws->f = WS_DOUBLES(n);
  ws->activation = WS_DOUBLES(n);
  ws->lambda = WS_DOUBLES(m);
  ws->infeasible_row = WS_INTS(m);
  ws->rscale = WS_DOUBLES(m);
  ws->rowmax = WS_DOUBLES((size_t)SOLVER_ROWMAX_COPIES * m);
  ws->dsc = WS_DOUBLES(m);
  ws->bval = WS_DOUBLES(nnz);
  ws->free_col = WS_INTS(nfree);
  ws->empty_unil = WS_INTS(n);
  double **mvec[] = {&ws->lam, &ws->lam_try, &ws->dlam, &ws->grad, &ws->grad_try, &ws->zg, &ws->rhs,
                     &ws->tau, &ws->tau_z, &ws->lambda_prev, &ws->lambda_prev2};
  for (size_t k = 0; k < sizeof mvec / sizeof mvec[0]; k++) *mvec[k] = WS_DOUBLES(m);
  ws->x = WS_DOUBLES(m > nfree ? m : nfree); /* also the minimum-norm reactions (nfree) */
  ws->tval = WS_DOUBLES(n);
  ws->act_try = WS_DOUBLES(n);
  ws->H = WS_DOUBLES(mm);
  ws->Hk = WS_DOUBLES(mm);
  ws->HZ = WS_DOUBLES(mp);
  ws->Zt = WS_DOUBLES(mp);
  ws->A = WS_DOUBLES(mf);
  ws->A_prev = WS_DOUBLES(mf);
  ws->AR = WS_DOUBLES(mf);
  ws->jpvt = WS_INTS(nfree);
  ws->Q = WS_DOUBLES(mm);
  ws->group_start = WS_INTS(n + 1);
  ws->group_col = WS_INTS(n);
  ws->bt = WS_DOUBLES(nnz);
  ws->bt_off = WS_INTS(n + 1);
  ws->gt = WS_DOUBLES(n);
  ws->ga = WS_DOUBLES((size_t)n + SOLVER_PAD4);
  ws->gidx = WS_INTS(n);
  ws->colpos = WS_INTS(n);
  ws->other_col = WS_INTS(n);
  ws->gbuf = WS_DOUBLES((size_t)SOLVER_GROUP_MAX_LEN * (SOLVER_GROUP_MAX_LEN + 2));
  ws->hpat_start = WS_INTS(m + 1);
  ws->hpat_row = WS_INTS(mm);
  if (hexi_arena_failed(a)) goto oom;
  /* LAPACK work size: the larger of the queries for dgeqp3 (m x nfree) and dorgqr (m x m). */
  {
    int info, lq = -1, nf = nfree ? nfree : 1;
    double q1 = 0, q2 = 0;
    dgeqp3_(&m, &nf, ws->A, &m, ws->jpvt, ws->tau, &q1, &lq, &info);
    dorgqr_(&m, &m, &m, ws->Q, &m, ws->tau, &q2, &lq, &info);
    ws->lwork = (int)fmax(fmax(q1, q2), 3.0 * (m + nf) + 1);
    ws->work = WS_DOUBLES(ws->lwork);
  }
  ws->ipopt = solver_ipopt_state_create(a, prob);
  ws->lp = solver_lp_state_create(a, prob);
  if (!ws->ipopt || !ws->lp || hexi_arena_failed(a)) goto oom;
  memcpy(ws->pat_col_start, prob->col_start, sizeof(int) * (size_t)(n + 1));
  memcpy(ws->pat_row, prob->row, sizeof(int) * (size_t)nnz);
  memcpy(ws->pat_kind, prob->kind, sizeof(int) * (size_t)n);
  solver_fast_analyse(prob, ws, keys, hmark);
  free(keys);
  free(hmark);
  return ws;
oom:
  free(keys);
  free(hmark);
  solver_workspace_destroy(ws);
  hexi_fail(err, HEXI_ECOMPUTE, "out of memory creating a solver workspace for %d equations and %d unknowns",
            prob->m, prob->n);
  return NULL;
}

void solver_workspace_reset(solver_workspace *ws) {
  if (ws) ws->have_prev = ws->have_prev2 = ws->chol_valid = 0;
}

/* Whether prob has the pattern ws was made for: sizes and the number of entries on every
 * solve (cheap), the whole pattern only in debug builds. */
static hexi_status check_fits(const solver_problem *prob, const solver_workspace *ws, hexi_error *err) {
  if (!prob) return hexi_fail(err, HEXI_EINPUT, "no problem given");
  int fits = prob->m == ws->m && prob->n == ws->n && prob->col_start && prob->col_start[prob->n] == ws->nnz;
#ifndef NDEBUG
  fits = fits && !memcmp(prob->col_start, ws->pat_col_start, sizeof(int) * (size_t)(ws->n + 1)) &&
         !memcmp(prob->row, ws->pat_row, sizeof(int) * (size_t)ws->nnz) &&
         !memcmp(prob->kind, ws->pat_kind, sizeof(int) * (size_t)ws->n);
#endif
  if (!fits)
    return hexi_fail(err, HEXI_EINPUT,
                     "the problem (m %d, n %d, %d entries) does not have the pattern of the workspace (m %d, n %d, %d "
                     "entries); a workspace solves the problems of the pattern it was created for",
                     prob->m, prob->n, prob->col_start ? prob->col_start[prob->n] : 0, ws->m, ws->n, ws->nnz);
  return HEXI_OK;
}

/* Check prob and opt, and point res at the workspace's arrays. */
static hexi_status solve_begin(const solver_problem *prob, const solver_options *opt_in, solver_workspace *ws,
                               solver_options *opt, solver_result *res, hexi_error *err) {
  *opt = opt_in ? *opt_in : solver_options_default();
  memset(res, 0, sizeof *res);
  res->status = SOLVER_ERROR;
  if (!ws) return hexi_fail(err, HEXI_EINPUT, "no solver workspace given");
  hexi_status st = check_fits(prob, ws, err);
  if (!st) st = solver_problem_check_values(prob, err);
  if (st) return st;
  if (opt->max_iter < 1) opt->max_iter = 1;
  if (!(opt->tol > 0)) opt->tol = solver_options_default().tol;
  res->n = prob->n;
  res->m = prob->m;
  res->f = ws->f;
  res->activation = ws->activation;
  res->multiplier = ws->lambda;
  res->infeasible_row = ws->infeasible_row;
  res->method = opt->method;
  return HEXI_OK;
}

/* The method opt asks for, alone: Ipopt, the min/max LP, or the fast polynomial path. */
static hexi_status run_method(const solver_problem *prob, const solver_options *opt, solver_workspace *ws,
                              solver_result *res, hexi_error *err) {
  res->method = opt->method;
  if (opt->method == SOLVER_IPOPT) return solver_ipopt_solve(prob, opt, ws, 1, res, err);
  if (prob->criterion.type == SOLVER_MINMAX) return solver_lp_minmax(prob, ws, res, err);
  return solver_fast_poly(prob, opt, ws, res, err);
}

/* After the method(s): activations, KKT residuals, time, and the warm start for the next
 * solve (the multipliers of an optimal result; none after any other). */
static void solve_end(const solver_problem *prob, solver_workspace *ws, solver_result *res, double t0) {
  for (int i = 0; i < prob->n; i++)
    ws->activation[i] =
        prob->kind[i] == SOLVER_UNILATERAL && prob->strength[i] > 0 ? ws->f[i] / prob->strength[i] : 0.0;
  solver_kkt(prob, ws->f, ws->lambda, &res->objective, &res->kkt_primal, &res->kkt_stationarity,
             &res->kkt_complementarity);
  double dn = 0;
  for (int j = 0; j < prob->m; j++) dn += prob->d[j] * prob->d[j];
  res->reaction_residual = res->method == SOLVER_FAST ? res->kkt_primal * fmax(1.0, sqrt(dn)) : 0.0;
  res->solve_ms = 1e3 * (hexi_now() - t0);
  if (res->status == SOLVER_OPTIMAL) {
    ws->have_prev2 = ws->have_prev;
    if (ws->have_prev) memcpy(ws->lambda_prev2, ws->lambda_prev, sizeof(double) * (size_t)prob->m);
    memcpy(ws->lambda_prev, ws->lambda, sizeof(double) * (size_t)prob->m);
    ws->have_prev = 1;
  } else {
    ws->have_prev = ws->have_prev2 = 0;
  }
}

hexi_status solver_solve(const solver_problem *prob, const solver_options *opt_in, solver_workspace *ws,
                         solver_result *res, hexi_error *err) {
  solver_options opt;
  hexi_status st = solve_begin(prob, opt_in, ws, &opt, res, err);
  if (st) return st;
  double t0 = hexi_now();
  st = run_method(prob, &opt, ws, res, err);
  if (st) {
    res->status = SOLVER_ERROR;
    ws->have_prev = ws->have_prev2 = 0;
    return st;
  }
  solve_end(prob, ws, res, t0);
  return HEXI_OK;
}

/* The frame policy. The method asked for runs first. When it is the fast path and it does
 * not finish:
 *   - the polynomial dual Newton stopped short (max_iter): the phase-1 LP decides — rows it
 *     cannot balance make the result infeasible (named, with the LP's closest forces and the
 *     fast path's multipliers; iterations of both); a feasible frame goes to Ipopt;
 *   - a numerical failure of the fast path, of the phase-1 LP or of the min/max LP: Ipopt
 *     (which then runs its own infeasibility diagnosis if it fails);
 *   - the min/max LP's own diagnosis (infeasible) stands.
 * A frame that went to Ipopt says method ipopt, its iterations add the fast path's (not the
 * phase-1 LP's) to Ipopt's, and *fell_back = 1. After any frame the fast path did not finish
 * the warm start is forgotten: the next frame starts cold. */
hexi_status solver_solve_frame(const solver_problem *prob, const solver_options *opt_in, solver_workspace *ws,
                               solver_result *res, int *fell_back, hexi_error *err) {
  solver_options opt;
  if (fell_back) *fell_back = 0;
  hexi_status st = solve_begin(prob, opt_in, ws, &opt, res, err);
  if (st) return st;
  double t0 = hexi_now();
  st = run_method(prob, &opt, ws, res, err);
  int fast = opt.method == SOLVER_FAST, to_ipopt = 0, unfinished = 0;
  if (fast) {
    int method_iter = res->iterations, diagnose = 1;
    to_ipopt = st == HEXI_ECOMPUTE;
    if (!st && res->status == SOLVER_MAX_ITER && prob->criterion.type == SOLVER_POLYNOMIAL) {
      int feasible = 1;
      st = solver_lp_phase1(prob, ws, res, &feasible, err);
      if (!st && !feasible) res->status = SOLVER_INFEASIBLE;
      to_ipopt = st == HEXI_ECOMPUTE || (!st && feasible);
      diagnose = st != HEXI_OK; /* the LP found the frame feasible: Ipopt need not ask again */
    }
    if (to_ipopt) {
      solver_options ref = opt;
      ref.method = SOLVER_IPOPT;
      hexi_error_clear(err);
      res->method = SOLVER_IPOPT;
      res->ninfeasible_row = 0;
      st = solver_ipopt_solve(prob, &ref, ws, diagnose, res, err);
      res->iterations += method_iter;
    }
    unfinished = to_ipopt || st || res->status != SOLVER_OPTIMAL;
  }
  if (st) {
    res->status = SOLVER_ERROR;
    ws->have_prev = ws->have_prev2 = 0;
  } else {
    solve_end(prob, ws, res, t0);
  }
  if (unfinished) solver_workspace_reset(ws);
  if (fell_back) *fell_back = !st && to_ipopt;
  return st;
}
