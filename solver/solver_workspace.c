/* Workspaces and the solve entry point: dispatch to the fast path, Ipopt or the LP, then
 * fill the KKT residuals the same way for every method. */
#include "solver/solver_internal.h"

#include <stdlib.h>
#include <string.h>

void dgeqp3_(const int *m, const int *n, double *a, const int *lda, int *jpvt, double *tau, double *work,
             const int *lwork, int *info);
void dorgqr_(const int *m, const int *n, const int *k, double *a, const int *lda, const double *tau, double *work,
             const int *lwork, int *info);

void solver_workspace_destroy(solver_workspace *ws) {
  if (!ws) return;
  double *dbl[] = {ws->f,     ws->activation, ws->lambda, ws->rscale, ws->rowmax,  ws->dsc,     ws->bval,  ws->lam,
                   ws->lam_try, ws->dlam,     ws->grad,   ws->grad_try, ws->zg,     ws->x,     ws->rhs,
                   ws->tval,  ws->act_try,    ws->H, ws->Zt, ws->bt, ws->gt, ws->ga,      ws->Hk,      ws->HZ,      ws->A,     ws->A_prev, ws->AR,
                   ws->tau,   ws->Q,          ws->work,   ws->lambda_prev, ws->lambda_prev2};
  for (size_t i = 0; i < sizeof dbl / sizeof dbl[0]; i++) free(dbl[i]);
  free(ws->infeasible_row);
  free(ws->group_start);
  free(ws->group_col);
  free(ws->keys);
  free(ws->pat_col_start);
  free(ws->pat_kind);
  free(ws->pat_row);
  free(ws->gbuf);
  free(ws->hmark);
  free(ws->bt_off);
  free(ws->gidx);
  free(ws->colpos);
  free(ws->other_col);
  free(ws->hpat_start);
  free(ws->hpat_row);
  free(ws->free_col);
  free(ws->jpvt);
  free(ws);
}

static double *dalloc(size_t count, int *ok) {
  double *p = calloc(count ? count : 1, sizeof *p);
  if (!p) *ok = 0;
  return p;
}

solver_workspace *solver_workspace_create(const solver_problem *prob, hexi_error *err) {
  if (!prob || prob->m < 1 || prob->n < 1) {
    hexi_fail(err, HEXI_EINPUT, "a workspace needs a problem with m >= 1 equations and n >= 1 unknowns");
    return NULL;
  }
  solver_workspace *ws = calloc(1, sizeof *ws);
  if (!ws) goto oom;
  int m = prob->m, n = prob->n, nnz = prob->nnz, ok = 1;
  int nfree = 0;
  for (int i = 0; i < n; i++) nfree += prob->kind[i] == SOLVER_FREE;
  ws->m = m;
  ws->n = n;
  ws->nnz = nnz;
  ws->nfree_max = nfree;
  size_t mm = (size_t)m * m, mf = (size_t)m * (nfree ? nfree : 1);
  ws->f = dalloc(n, &ok);
  ws->activation = dalloc(n, &ok);
  ws->lambda = dalloc(m, &ok);
  ws->rscale = dalloc(m, &ok);
  ws->rowmax = dalloc((size_t)SOLVER_ROWMAX_COPIES * m, &ok);
  ws->dsc = dalloc(m, &ok);
  ws->bval = dalloc(nnz, &ok);
  ws->lam = dalloc(m, &ok);
  ws->lam_try = dalloc(m, &ok);
  ws->dlam = dalloc(m, &ok);
  ws->grad = dalloc(m, &ok);
  ws->grad_try = dalloc(m, &ok);
  ws->zg = dalloc(m, &ok);
  ws->x = dalloc(m, &ok);
  ws->rhs = dalloc(m, &ok);
  ws->tval = dalloc(n, &ok);
  ws->act_try = dalloc(n, &ok);
  ws->H = dalloc(mm, &ok);
  ws->Hk = dalloc(mm, &ok);
  ws->HZ = dalloc((size_t)m * (m + SOLVER_PAD4), &ok);
  ws->Zt = dalloc((size_t)m * (m + SOLVER_PAD4), &ok);
  ws->bt = dalloc(nnz, &ok);
  ws->gt = dalloc(n, &ok);
  ws->ga = dalloc((size_t)n + SOLVER_PAD4, &ok);
  ws->bt_off = calloc((size_t)n + 1, sizeof(int));
  ws->gidx = calloc((size_t)n, sizeof(int));
  ws->colpos = calloc((size_t)n, sizeof(int));
  ws->other_col = calloc((size_t)n, sizeof(int));
  ws->hmark = calloc(mm, 1);
  ws->hpat_start = calloc((size_t)m + 1, sizeof(int));
  ws->hpat_row = calloc(mm, sizeof(int));
  ws->A = dalloc(mf, &ok);
  ws->A_prev = dalloc(mf, &ok);
  ws->AR = dalloc(mf, &ok);
  ws->tau = dalloc(m, &ok);
  ws->Q = dalloc(mm, &ok);
  ws->lambda_prev = dalloc(m, &ok);
  ws->lambda_prev2 = dalloc(m, &ok);
  ws->infeasible_row = calloc((size_t)m, sizeof *ws->infeasible_row);
  ws->free_col = calloc((size_t)(nfree ? nfree : 1), sizeof *ws->free_col);
  ws->jpvt = calloc((size_t)(nfree ? nfree : 1), sizeof *ws->jpvt);
  ws->group_start = calloc((size_t)n + 1, sizeof(int));
  ws->group_col = calloc((size_t)n, sizeof(int));
  ws->keys = calloc((size_t)n, sizeof *ws->keys);
  ws->pat_col_start = calloc((size_t)n + 1, sizeof(int));
  ws->pat_kind = calloc((size_t)n, sizeof(int));
  ws->pat_row = calloc((size_t)nnz + 1, sizeof(int));
  ws->gbuf = dalloc((size_t)SOLVER_GROUP_MAX_LEN * (SOLVER_GROUP_MAX_LEN + 2), &ok);
  if (!ok || !ws->infeasible_row || !ws->free_col || !ws->jpvt || !ws->group_start || !ws->group_col || !ws->keys ||
      !ws->pat_col_start || !ws->pat_kind || !ws->pat_row || !ws->hmark || !ws->bt_off || !ws->gidx || !ws->colpos || !ws->other_col || !ws->hpat_start || !ws->hpat_row)
    goto oom;
  /* LAPACK work size: the larger of the queries for dgeqp3 (m x nfree) and dorgqr (m x m). */
  {
    int info, lq = -1, nf = nfree ? nfree : 1;
    double q1 = 0, q2 = 0;
    dgeqp3_(&m, &nf, ws->A, &m, ws->jpvt, ws->tau, &q1, &lq, &info);
    dorgqr_(&m, &m, &m, ws->Q, &m, ws->tau, &q2, &lq, &info);
    ws->lwork = (int)fmax(fmax(q1, q2), 3.0 * (m + nf) + 1);
    ws->work = dalloc((size_t)ws->lwork, &ok);
    if (!ok) goto oom;
  }
  return ws;
oom:
  solver_workspace_destroy(ws);
  hexi_fail(err, HEXI_ECOMPUTE, "out of memory creating a solver workspace for %d equations and %d unknowns",
            prob->m, prob->n);
  return NULL;
}

void solver_workspace_reset(solver_workspace *ws) {
  if (ws) ws->have_prev = ws->have_prev2 = ws->chol_valid = 0;
}

hexi_status solver_solve(const solver_problem *prob, const solver_options *opt_in, solver_workspace *ws,
                         solver_result *res, hexi_error *err) {
  solver_options opt = opt_in ? *opt_in : solver_options_default();
  memset(res, 0, sizeof *res);
  res->status = SOLVER_ERROR;
  if (!ws) return hexi_fail(err, HEXI_EINPUT, "no solver workspace given");
  hexi_status st = solver_problem_check(prob, err);
  if (st) return st;
  int nfree = 0;
  for (int i = 0; i < prob->n; i++) nfree += prob->kind[i] == SOLVER_FREE;
  if (prob->m != ws->m || prob->n != ws->n || prob->col_start[prob->n] > ws->nnz || nfree > ws->nfree_max)
    return hexi_fail(err, HEXI_EINPUT,
                     "problem (m %d, n %d, %d entries, %d free) does not fit the workspace (m %d, n %d, %d entries, "
                     "%d free); create a workspace for it",
                     prob->m, prob->n, prob->col_start[prob->n], nfree, ws->m, ws->n, ws->nnz, ws->nfree_max);
  if (opt.max_iter < 1) opt.max_iter = 1;
  if (!(opt.tol > 0)) opt.tol = solver_options_default().tol;
  res->n = prob->n;
  res->m = prob->m;
  res->f = ws->f;
  res->activation = ws->activation;
  res->multiplier = ws->lambda;
  res->infeasible_row = ws->infeasible_row;
  res->method = opt.method;
  double t0 = hexi_now();
  if (opt.method == SOLVER_IPOPT) st = solver_ipopt_solve(prob, &opt, ws, res, err);
  else if (prob->criterion.type == SOLVER_MINMAX) st = solver_lp_minmax(prob, ws, res, err);
  else st = solver_fast_poly(prob, &opt, ws, res, err);
  if (st) {
    res->status = SOLVER_ERROR;
    ws->have_prev = ws->have_prev2 = 0;
    return st;
  }
  for (int i = 0; i < prob->n; i++)
    ws->activation[i] =
        prob->kind[i] == SOLVER_UNILATERAL && prob->strength[i] > 0 ? ws->f[i] / prob->strength[i] : 0.0;
  solver_kkt(prob, ws->f, ws->lambda, &res->objective, &res->kkt_primal, &res->kkt_stationarity,
             &res->kkt_complementarity);
  double dn = 0;
  for (int j = 0; j < prob->m; j++) dn += prob->d[j] * prob->d[j];
  res->reaction_residual = opt.method == SOLVER_FAST ? res->kkt_primal * fmax(1.0, sqrt(dn)) : 0.0;
  res->solve_ms = 1e3 * (hexi_now() - t0);
  if (res->status == SOLVER_OPTIMAL) {
    ws->have_prev2 = ws->have_prev;
    if (ws->have_prev) memcpy(ws->lambda_prev2, ws->lambda_prev, sizeof(double) * (size_t)prob->m);
    memcpy(ws->lambda_prev, ws->lambda, sizeof(double) * (size_t)prob->m);
    ws->have_prev = 1;
  } else {
    ws->have_prev = ws->have_prev2 = 0;
  }
  return HEXI_OK;
}

hexi_status solver_solve_frame(const solver_problem *prob, const solver_options *opt_in, solver_workspace *ws,
                               solver_result *res, int *fell_back, hexi_error *err) {
  solver_options opt = opt_in ? *opt_in : solver_options_default();
  hexi_status st = solver_solve(prob, &opt, ws, res, err);
  int fast = opt.method == SOLVER_FAST;
  if (fast && (st == HEXI_ECOMPUTE || (!st && res->status != SOLVER_OPTIMAL))) {
    /* the reference solver for the frames the fast path does not finish */
    solver_options ref = opt;
    ref.method = SOLVER_IPOPT;
    hexi_error_clear(err);
    st = solver_solve(prob, &ref, ws, res, err);
    solver_workspace_reset(ws);
  }
  if (fell_back) *fell_back = !st && fast && res->method == SOLVER_IPOPT;
  return st;
}
