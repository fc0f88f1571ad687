/* LPs with GLPK: the min/max criterion, and the phase-1 LP that diagnoses infeasibility
 * by finding the smallest (L1) imbalance of the scaled equations and naming the rows that
 * keep one. Rows are scaled as in the fast path (largest |N_i C_ji| of a row becomes 1) and
 * unilateral unknowns are activations, so both LPs are well scaled.
 *
 * Built once: both LPs are laid out for the workspace's pattern when it is created (the
 * index arrays ia/ja of every entry, from the workspace's arena) and created in GLPK at
 * their first solve; every solve then refills only numbers — row and column bounds, the
 * entries (glp_load_matrix with the same ia/ja, so the matrix is stored in the same order
 * as a freshly built problem), the starting basis — and runs the simplex. Sizes never
 * depend on the values: every unknown is a column, a unilateral unknown of strength 0 a
 * column fixed at 0 whose entries are 0 (GLPK stores no zero entries; a fixed non-basic
 * column never enters the basis), and its min/max row a_i - t <= 0 is free and empty.
 * Every GLPK call that may allocate is bracketed by hexi_library_call_begin/end.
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

/* One LP: its GLPK problem and the entries it is loaded with. */
typedef struct lp_one {
  glp_prob *lp;   /* NULL until its first solve */
  int nrow, ncol; /* rows and columns, fixed by the pattern */
  int ne;         /* entries: the nnz of C (columns 1..n, refilled per solve), then constant ones */
  int *ia, *ja;   /* row and column of entry k = 1..ne (ne + 1) */
  double *ar;     /* its value (ne + 1) */
} lp_one;

struct solver_lp_state {
  int nu;           /* unilateral unknowns */
  /* phase-1: rows 1..m the scaled equations; columns 1..n the unknowns (activations for
   * unilateral ones), then for row j the imbalance columns n + 2j + 1 (+) and n + 2j + 2 (-) */
  lp_one phase1;
  /* min/max: rows 1..m the scaled equations, then m + q: a_i - t <= 0 for the q-th unilateral
   * unknown i; columns 1..n the unknowns, n + 1 the largest activation t */
  lp_one minmax;
};

static int is_active_unknown(const solver_problem *p, int i) {
  return p->kind[i] == SOLVER_FREE || p->strength[i] > 0;
}

static int lp_one_alloc(hexi_arena *arena, lp_one *o, int nrow, int ncol, int ne) {
  o->nrow = nrow;
  o->ncol = ncol;
  o->ne = ne;
  o->ia = hexi_arena_alloc(arena, (size_t)ne + 1, sizeof *o->ia);
  o->ja = hexi_arena_alloc(arena, (size_t)ne + 1, sizeof *o->ja);
  o->ar = hexi_arena_alloc(arena, (size_t)ne + 1, sizeof *o->ar);
  return o->ia && o->ja && o->ar;
}

struct solver_lp_state *solver_lp_state_create(hexi_arena *arena, const solver_problem *p) {
  int m = p->m, n = p->n, nnz = p->col_start[n], nu = 0;
  for (int i = 0; i < n; i++) nu += p->kind[i] == SOLVER_UNILATERAL;
  struct solver_lp_state *s = hexi_arena_alloc(arena, 1, sizeof *s);
  if (!s || !lp_one_alloc(arena, &s->phase1, m, n + 2 * m, nnz + 2 * m) ||
      !lp_one_alloc(arena, &s->minmax, m + nu, n + 1, nnz + 2 * nu))
    return NULL;
  s->nu = nu;
  lp_one *ph = &s->phase1, *mm = &s->minmax;
  for (int i = 0; i < n; i++) /* the entries of C, column by column, in both */
    for (int k = p->col_start[i]; k < p->col_start[i + 1]; k++) {
      ph->ia[k + 1] = mm->ia[k + 1] = p->row[k] + 1;
      ph->ja[k + 1] = mm->ja[k + 1] = i + 1;
    }
  for (int j = 0, e = nnz + 1; j < m; j++)
    for (int sg = 0; sg < 2; sg++, e++) {
      ph->ia[e] = j + 1;
      ph->ja[e] = n + 2 * j + sg + 1;
      ph->ar[e] = sg ? -1.0 : 1.0;
    }
  for (int i = 0, q = 0, e = nnz + 1; i < n; i++) {
    if (p->kind[i] != SOLVER_UNILATERAL) continue;
    mm->ia[e] = mm->ia[e + 1] = m + 1 + q++;
    mm->ja[e++] = i + 1;
    mm->ja[e++] = n + 1;
  }
  return s;
}

void solver_lp_state_destroy(struct solver_lp_state *s) {
  if (!s) return;
  hexi_library_call_begin();
  if (s->phase1.lp) glp_delete_prob(s->phase1.lp);
  if (s->minmax.lp) glp_delete_prob(s->minmax.lp);
  hexi_library_call_end();
  s->phase1.lp = s->minmax.lp = NULL;
}

/* The numbers both LPs share, for this solve: row scales (as in the fast path), the
 * equality rows 1..m at rscale_j d_j, the unknowns' columns (free; fixed at 0 for strength 0;
 * activations in [0, upper] or [0, inf)) and their scaled entries. */
static void lp_fill_common(const solver_problem *p, solver_workspace *ws, lp_one *o) {
  solver_row_scales(p, ws->rscale);
  for (int i = 0; i < p->n; i++) {
    double s = p->kind[i] == SOLVER_UNILATERAL ? p->strength[i] : 1.0;
    for (int k = p->col_start[i]; k < p->col_start[i + 1]; k++) o->ar[k + 1] = ws->rscale[p->row[k]] * s * p->val[k];
  }
  hexi_library_call_begin();
  for (int j = 0; j < p->m; j++) {
    double r = ws->rscale[j] * p->d[j];
    glp_set_row_bnds(o->lp, j + 1, GLP_FX, r, r);
  }
  for (int i = 0; i < p->n; i++) {
    if (p->kind[i] == SOLVER_FREE) glp_set_col_bnds(o->lp, i + 1, GLP_FR, 0, 0);
    else if (!(p->strength[i] > 0)) glp_set_col_bnds(o->lp, i + 1, GLP_FX, 0, 0);
    else if (isfinite(p->upper[i])) glp_set_col_bnds(o->lp, i + 1, GLP_DB, 0, p->upper[i]);
    else glp_set_col_bnds(o->lp, i + 1, GLP_LO, 0, 0);
  }
  hexi_library_call_end();
}

/* Create o's GLPK problem at its first use: sizes, and the extra columns (from column
 * first_extra on: the imbalance columns, or t) bounded below by 0 with cost 1. */
static int lp_ensure(lp_one *o, int first_extra) {
  if (o->lp) return 1;
  hexi_library_call_begin();
  glp_prob *lp = glp_create_prob();
  glp_set_obj_dir(lp, GLP_MIN);
  glp_add_rows(lp, o->nrow);
  glp_add_cols(lp, o->ncol);
  for (int c = first_extra; c <= o->ncol; c++) {
    glp_set_col_bnds(lp, c, GLP_LO, 0, 0);
    glp_set_obj_coef(lp, c, 1.0);
  }
  hexi_library_call_end();
  o->lp = lp;
  return lp != NULL;
}

/* Load the entries and run the simplex from the basis already set; adds its iterations. */
static int lp_run(lp_one *o, int *iterations) {
  glp_smcp parm;
  hexi_library_call_begin();
  glp_load_matrix(o->lp, o->ne, o->ia, o->ja, o->ar);
  int it0 = glp_get_it_cnt(o->lp); /* the count is kept across solves of one problem */
  glp_term_out(GLP_OFF);           /* GLPK's scaler prints otherwise; errors come back as codes */
  glp_init_smcp(&parm);
  parm.msg_lev = GLP_MSG_OFF;
  parm.presolve = GLP_OFF; /* keeps the basis set by the caller; no glp_scale_prob: see the top */
  int rc = glp_simplex(o->lp, &parm);
  int it1 = glp_get_it_cnt(o->lp);
  hexi_library_call_end();
  *iterations += it1 >= it0 ? it1 - it0 : it1;
  return rc;
}

/* Forces from the LP columns (activations times strength for unilateral unknowns). */
static void lp_forces(const solver_problem *p, const lp_one *o, double *f) {
  for (int i = 0; i < p->n; i++) {
    double x = is_active_unknown(p, i) ? glp_get_col_prim(o->lp, i + 1) : 0.0;
    f[i] = p->kind[i] == SOLVER_UNILATERAL ? x * p->strength[i] : x;
    if (p->kind[i] == SOLVER_UNILATERAL && f[i] < 0) f[i] = 0;
  }
}

/* Imbalance of the scaled equations at the LP's point: ws->rhs[j] = rscale_j d_j - (scaled C x)_j
 * over the unknowns' columns (not the imbalance columns). Returns the largest
 * |ws->rhs[j]| / max(1, |rscale_j d_j|). */
static double lp_check(const solver_problem *p, solver_workspace *ws, const lp_one *o) {
  for (int j = 0; j < p->m; j++) ws->rhs[j] = ws->rscale[j] * p->d[j];
  for (int i = 0; i < p->n; i++) {
    if (!is_active_unknown(p, i)) continue;
    double x = glp_get_col_prim(o->lp, i + 1);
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
  lp_one *o = &ws->lp->phase1;
  int n = p->n;
  *feasible = 1;
  res->ninfeasible_row = 0;
  if (!lp_ensure(o, n + 1)) return hexi_fail(err, HEXI_ECOMPUTE, "out of memory building the phase-1 LP");
  lp_fill_common(p, ws, o);
  /* starting basis: for row j the imbalance column that carries rscale_j d_j with the right
   * sign, every equality row and unknown non-basic */
  hexi_library_call_begin();
  for (int j = 0; j < p->m; j++) {
    for (int s = 0; s < 2; s++)
      glp_set_col_stat(o->lp, n + 2 * j + s + 1, (s == 0) == (p->d[j] >= 0) ? GLP_BS : GLP_NL);
    glp_set_row_stat(o->lp, j + 1, GLP_NS);
  }
  for (int c = 1; c <= n; c++) glp_set_col_stat(o->lp, c, glp_get_col_type(o->lp, c) == GLP_FR ? GLP_NF : GLP_NL);
  hexi_library_call_end();
  int rc = lp_run(o, &res->iterations);
  if (rc || glp_get_status(o->lp) != GLP_OPT)
    return hexi_fail(err, HEXI_ECOMPUTE, "the phase-1 LP (GLPK) failed (code %d, status %d)", rc,
                     glp_get_status(o->lp));
  /* The rows GLPK leaves unbalanced must be the rows its point leaves unbalanced. */
  lp_check(p, ws, o);
  for (int j = 0; j < p->m; j++) {
    double e = glp_get_col_prim(o->lp, n + 2 * j + 1) - glp_get_col_prim(o->lp, n + 2 * j + 2);
    double tol = SOLVER_INFEASIBLE_TOL * fmax(1.0, fabs(ws->rscale[j] * p->d[j]));
    if (fabs(e - ws->rhs[j]) > tol)
      return hexi_fail(err, HEXI_ECOMPUTE,
                       "the phase-1 LP (GLPK) is numerically unreliable: its imbalance of row %d is %.3g, its "
                       "forces leave %.3g (scaled units)", j, e, ws->rhs[j]);
    if (fabs(ws->rhs[j]) > tol) ws->infeasible_row[res->ninfeasible_row++] = j;
  }
  if (res->ninfeasible_row) {
    *feasible = 0;
    lp_forces(p, o, ws->f);
  }
  return HEXI_OK;
}

hexi_status solver_lp_minmax(const solver_problem *p, solver_workspace *ws, solver_result *res, hexi_error *err) {
  lp_one *o = &ws->lp->minmax;
  int n = p->n, m = p->m, nnz = p->col_start[n];
  if (!lp_ensure(o, n + 1)) return hexi_fail(err, HEXI_ECOMPUTE, "out of memory building the min/max LP");
  lp_fill_common(p, ws, o);
  /* t: the largest activation, the objective; rows a_i - t <= 0 (free and empty for strength 0) */
  hexi_library_call_begin();
  for (int i = 0, q = 0; i < n; i++) {
    if (p->kind[i] != SOLVER_UNILATERAL) continue;
    int on = p->strength[i] > 0;
    glp_set_row_bnds(o->lp, m + 1 + q, on ? GLP_UP : GLP_FR, 0, 0);
    o->ar[nnz + 2 * q + 1] = on ? 1.0 : 0.0;
    o->ar[nnz + 2 * q + 2] = on ? -1.0 : 0.0;
    q++;
  }
  glp_std_basis(o->lp); /* the basis of a fresh problem: every row basic */
  hexi_library_call_end();
  int rc = lp_run(o, &res->iterations);
  int status = glp_get_status(o->lp);
  if (rc == 0 && status == GLP_OPT) {
    double resid = lp_check(p, ws, o);
    if (resid > SOLVER_INFEASIBLE_TOL)
      return hexi_fail(err, HEXI_ECOMPUTE,
                       "the min/max LP (GLPK) is numerically unreliable: its optimum misses the equations by %.3g "
                       "(scaled, relative)", resid);
    lp_forces(p, o, ws->f);
    for (int j = 0; j < m; j++) ws->lambda[j] = ws->rscale[j] * glp_get_row_dual(o->lp, j + 1);
    res->status = SOLVER_OPTIMAL;
    return HEXI_OK;
  }
  if (rc != 0 && rc != GLP_ENOPFS && rc != GLP_ENODFS)
    return hexi_fail(err, HEXI_ECOMPUTE, "the min/max LP (GLPK) failed (code %d)", rc);
  for (int j = 0; j < m; j++) ws->lambda[j] = 0;
  int feasible = 1;
  hexi_status st = solver_lp_phase1(p, ws, res, &feasible, err);
  if (st) return st;
  res->status = feasible ? SOLVER_ERROR : SOLVER_INFEASIBLE;
  if (feasible) return hexi_fail(err, HEXI_ECOMPUTE, "the min/max LP (GLPK) ended with status %d", status);
  return HEXI_OK;
}
