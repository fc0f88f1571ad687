/* LPs with GLPK: the min/max criterion, and the phase-1 LP that diagnoses infeasibility
 * by finding the smallest (L1) imbalance of the scaled equations and naming the rows that
 * keep one. Rows are scaled as in the fast path (largest |N_i C_ji| of a row becomes 1) and
 * unilateral unknowns are activations, so both LPs are well scaled.
 *
 * Safeguards (gait2392 with weak pelvis residuals broke each of them):
 * - no glp_scale_prob: on these rows (muscle entries N C ~ 1e3 next to joint-reaction entries
 *   ~1e-5 .. 1) GLPK's automatic scaling blows the reaction columns up by many orders, and
 *   its simplex then reports "optimal" for points that miss the equations by 1e-1, or
 *   "no feasible solution" / "unbounded" for the phase-1 LP, which has neither;
 * - the phase-1 LP starts from the basis of the imbalance columns (one per row, of the sign
 *   of d_j): feasible and the identity, so GLPK never runs its own phase 1 on it;
 * - every answer is checked against the equations in double precision (lp_check), and the
 *   rows are named from that check, not from GLPK's imbalance variables. */
#include "solver/solver_internal.h"

#include <glpk.h>
#include <stdlib.h>
#include <string.h>

static int is_active_unknown(const solver_problem *p, int i) {
  return p->kind[i] == SOLVER_FREE || p->strength[i] > 0;
}

/* Build the equality rows 1..m and one column per active unknown (GLPK column ids in colid,
 * 0 for skipped unknowns), plus `extra` further entries of room. Returns NULL when out of memory. */
typedef struct lp_build {
  glp_prob *lp;
  int *colid;  /* GLPK column of each unknown, 0 when not in the LP (n) */
  int *ia, *ja;
  double *ar;
  int ne, cap;
} lp_build;

static void lp_free(lp_build *b) {
  if (b->lp) glp_delete_prob(b->lp);
  free(b->colid);
  free(b->ia);
  free(b->ja);
  free(b->ar);
}

static int lp_push(lp_build *b, int i, int j, double v) {
  if (b->ne + 1 >= b->cap) return 0;
  b->ne++;
  b->ia[b->ne] = i;
  b->ja[b->ne] = j;
  b->ar[b->ne] = v;
  return 1;
}

static int lp_begin(const solver_problem *p, solver_workspace *ws, lp_build *b, int extra) {
  memset(b, 0, sizeof *b);
  solver_row_scales(p, ws->rscale);
  b->cap = p->col_start[p->n] + extra + 2;
  b->colid = calloc((size_t)p->n + 1, sizeof *b->colid);
  b->ia = malloc(sizeof(int) * (size_t)b->cap);
  b->ja = malloc(sizeof(int) * (size_t)b->cap);
  b->ar = malloc(sizeof(double) * (size_t)b->cap);
  if (!b->colid || !b->ia || !b->ja || !b->ar) return 0;
  b->lp = glp_create_prob();
  glp_set_obj_dir(b->lp, GLP_MIN);
  glp_add_rows(b->lp, p->m);
  for (int j = 0; j < p->m; j++) {
    double r = ws->rscale[j] * p->d[j];
    glp_set_row_bnds(b->lp, j + 1, GLP_FX, r, r);
  }
  int ncol = 0;
  for (int i = 0; i < p->n; i++)
    if (is_active_unknown(p, i)) ncol++;
  if (ncol) glp_add_cols(b->lp, ncol);
  int c = 0;
  for (int i = 0; i < p->n; i++) {
    if (!is_active_unknown(p, i)) continue;
    b->colid[i] = ++c;
    double s = p->kind[i] == SOLVER_UNILATERAL ? p->strength[i] : 1.0;
    if (p->kind[i] == SOLVER_FREE) glp_set_col_bnds(b->lp, c, GLP_FR, 0, 0);
    else if (isfinite(p->upper[i])) glp_set_col_bnds(b->lp, c, GLP_DB, 0, p->upper[i]);
    else glp_set_col_bnds(b->lp, c, GLP_LO, 0, 0);
    for (int k = p->col_start[i]; k < p->col_start[i + 1]; k++)
      if (!lp_push(b, p->row[k] + 1, c, ws->rscale[p->row[k]] * s * p->val[k])) return 0;
  }
  return 1;
}

static int lp_run(lp_build *b, int *iterations) {
  glp_term_out(GLP_OFF); /* GLPK's scaler prints otherwise; errors come back as codes */
  glp_load_matrix(b->lp, b->ne, b->ia, b->ja, b->ar);
  glp_smcp parm;
  glp_init_smcp(&parm);
  parm.msg_lev = GLP_MSG_OFF;
  parm.presolve = GLP_OFF; /* keeps the basis set by the caller; no glp_scale_prob: see the top */
  int rc = glp_simplex(b->lp, &parm);
  *iterations += glp_get_it_cnt(b->lp);
  return rc;
}

/* Forces from the LP columns (activations times strength for unilateral unknowns). */
static void lp_forces(const solver_problem *p, const lp_build *b, double *f) {
  for (int i = 0; i < p->n; i++) {
    double x = b->colid[i] ? glp_get_col_prim(b->lp, b->colid[i]) : 0.0;
    f[i] = p->kind[i] == SOLVER_UNILATERAL ? x * p->strength[i] : x;
    if (p->kind[i] == SOLVER_UNILATERAL && f[i] < 0) f[i] = 0;
  }
}

/* Imbalance of the scaled equations at the LP's point: ws->rhs[j] = rscale_j d_j - (scaled C x)_j
 * over the unknowns' columns (not the imbalance columns). Returns the largest
 * |ws->rhs[j]| / max(1, |rscale_j d_j|). */
static double lp_check(const solver_problem *p, solver_workspace *ws, const lp_build *b) {
  for (int j = 0; j < p->m; j++) ws->rhs[j] = ws->rscale[j] * p->d[j];
  for (int i = 0; i < p->n; i++) {
    if (!b->colid[i]) continue;
    double x = glp_get_col_prim(b->lp, b->colid[i]);
    double s = p->kind[i] == SOLVER_UNILATERAL ? p->strength[i] : 1.0;
    for (int k = p->col_start[i]; k < p->col_start[i + 1]; k++)
      ws->rhs[p->row[k]] -= ws->rscale[p->row[k]] * s * p->val[k] * x;
  }
  double worst = 0;
  for (int j = 0; j < p->m; j++) worst = fmax(worst, fabs(ws->rhs[j]) / fmax(1.0, fabs(ws->rscale[j] * p->d[j])));
  return worst;
}

hexi_status solver_lp_phase1(const solver_problem *p, solver_workspace *ws, solver_result *res, int *feasible,
                             hexi_error *err) {
  lp_build b;
  *feasible = 1;
  res->ninfeasible_row = 0;
  if (!lp_begin(p, ws, &b, 2 * p->m)) {
    lp_free(&b);
    return hexi_fail(err, HEXI_ECOMPUTE, "out of memory building the phase-1 LP");
  }
  int base = glp_get_num_cols(b.lp);
  glp_add_cols(b.lp, 2 * p->m);
  for (int j = 0; j < p->m; j++) {
    for (int s = 0; s < 2; s++) {
      int c = base + 2 * j + s + 1;
      glp_set_col_bnds(b.lp, c, GLP_LO, 0, 0);
      glp_set_obj_coef(b.lp, c, 1.0);
      lp_push(&b, j + 1, c, s ? -1.0 : 1.0);
      /* starting basis: the imbalance column that carries rscale_j d_j with the right sign */
      glp_set_col_stat(b.lp, c, (s == 0) == (p->d[j] >= 0) ? GLP_BS : GLP_NL);
    }
    glp_set_row_stat(b.lp, j + 1, GLP_NS);
  }
  for (int c = 1; c <= base; c++) glp_set_col_stat(b.lp, c, glp_get_col_type(b.lp, c) == GLP_FR ? GLP_NF : GLP_NL);
  int rc = lp_run(&b, &res->iterations);
  if (rc || glp_get_status(b.lp) != GLP_OPT) {
    int status = glp_get_status(b.lp);
    lp_free(&b);
    return hexi_fail(err, HEXI_ECOMPUTE, "the phase-1 LP (GLPK) failed (code %d, status %d)", rc, status);
  }
  /* The rows GLPK leaves unbalanced must be the rows its point leaves unbalanced. */
  lp_check(p, ws, &b);
  for (int j = 0; j < p->m; j++) {
    double e = glp_get_col_prim(b.lp, base + 2 * j + 1) - glp_get_col_prim(b.lp, base + 2 * j + 2);
    double tol = SOLVER_INFEASIBLE_TOL * fmax(1.0, fabs(ws->rscale[j] * p->d[j]));
    if (fabs(e - ws->rhs[j]) > tol) {
      lp_free(&b);
      return hexi_fail(err, HEXI_ECOMPUTE,
                       "the phase-1 LP (GLPK) is numerically unreliable: its imbalance of row %d is %.3g, its "
                       "forces leave %.3g (scaled units)", j, e, ws->rhs[j]);
    }
    if (fabs(ws->rhs[j]) > tol) ws->infeasible_row[res->ninfeasible_row++] = j;
  }
  if (res->ninfeasible_row) {
    *feasible = 0;
    lp_forces(p, &b, ws->f);
  }
  lp_free(&b);
  return HEXI_OK;
}

hexi_status solver_lp_minmax(const solver_problem *p, solver_workspace *ws, solver_result *res, hexi_error *err) {
  lp_build b;
  int nu = 0;
  for (int i = 0; i < p->n; i++)
    if (p->kind[i] == SOLVER_UNILATERAL && p->strength[i] > 0) nu++;
  if (!lp_begin(p, ws, &b, 2 * nu)) {
    lp_free(&b);
    return hexi_fail(err, HEXI_ECOMPUTE, "out of memory building the min/max LP");
  }
  /* t: the largest activation, the objective; rows a_i - t <= 0. */
  int tcol = glp_get_num_cols(b.lp) + 1;
  glp_add_cols(b.lp, 1);
  glp_set_col_bnds(b.lp, tcol, GLP_LO, 0, 0);
  glp_set_obj_coef(b.lp, tcol, 1.0);
  if (nu) glp_add_rows(b.lp, nu);
  int r = p->m;
  for (int i = 0; i < p->n; i++) {
    if (!(p->kind[i] == SOLVER_UNILATERAL && p->strength[i] > 0)) continue;
    r++;
    glp_set_row_bnds(b.lp, r, GLP_UP, 0, 0);
    lp_push(&b, r, b.colid[i], 1.0);
    lp_push(&b, r, tcol, -1.0);
  }
  int rc = lp_run(&b, &res->iterations);
  int status = glp_get_status(b.lp);
  if (rc == 0 && status == GLP_OPT) {
    double resid = lp_check(p, ws, &b);
    if (resid > SOLVER_INFEASIBLE_TOL) {
      lp_free(&b);
      return hexi_fail(err, HEXI_ECOMPUTE,
                       "the min/max LP (GLPK) is numerically unreliable: its optimum misses the equations by %.3g "
                       "(scaled, relative)", resid);
    }
    lp_forces(p, &b, ws->f);
    for (int j = 0; j < p->m; j++) ws->lambda[j] = ws->rscale[j] * glp_get_row_dual(b.lp, j + 1);
    lp_free(&b);
    res->status = SOLVER_OPTIMAL;
    return HEXI_OK;
  }
  lp_free(&b);
  if (rc != 0 && rc != GLP_ENOPFS && rc != GLP_ENODFS)
    return hexi_fail(err, HEXI_ECOMPUTE, "the min/max LP (GLPK) failed (code %d)", rc);
  for (int j = 0; j < p->m; j++) ws->lambda[j] = 0;
  int feasible = 1;
  hexi_status st = solver_lp_phase1(p, ws, res, &feasible, err);
  if (st) return st;
  res->status = feasible ? SOLVER_ERROR : SOLVER_INFEASIBLE;
  if (feasible) return hexi_fail(err, HEXI_ECOMPUTE, "the min/max LP (GLPK) ended with status %d", status);
  return HEXI_OK;
}
