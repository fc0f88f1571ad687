/* The reference path: Ipopt 3.11 through its C interface on the primal problem, in
 * activations a_i = f_i / N_i for unilateral unknowns (rows scaled as in the fast path).
 * Polynomial: minimise sum a_i^p. Min/max: minimise t subject to a_i - t <= 0.
 * Allocates (Ipopt builds its own problem each call): it is the baseline, not the hot path. */
#include "solver/solver_internal.h"

#include <coin/IpStdCInterface.h>
#include <stdlib.h>
#include <string.h>

#define IPOPT_TOL 1e-16      /* Ipopt's tol, constr_viol_tol, dual_inf_tol and compl_inf_tol */
#define IPOPT_TOL_MINMAX 1e-12 /* the same for min/max: on these degenerate LPs Ipopt creeps for thousands of
                                 iterations below this (and stops short of 1e-16); our KKT check judges */
#define IPOPT_MIN_ITER 3000  /* Ipopt iteration limit at least this */
#define IPOPT_START_ACT 0.1  /* starting activation (or half the upper bound when smaller) */
#define IPOPT_MU_MIN 1e-20  /* let the barrier go far below the default for exact complementarity */
#define IPOPT_ACCEPT_KKT 1e-9 /* KKT residuals (solver_kkt) that make any Ipopt stop an optimum */
#define IPOPT_ACCEPTABLE_TOL 1e-12 /* Ipopt's acceptable_tol (its default 1e-6 is too loose for a reference) */
#define IPOPT_INF 2e19       /* Ipopt's infinity */

typedef struct ipopt_data {
  const solver_problem *p;
  const double *rscale;
  int nvar, nu;     /* variables; the first nu are activations of unilateral unknowns */
  int minmax;       /* 1: variable nvar-1 is t */
  int *var_col;     /* unknown of each variable except t (nvar) */
  double *scale;    /* column scale of each variable: N_i (unilateral) or 1 (nvar) */
  int nnz;          /* Jacobian entries of the equality rows */
  int iterations;
} ipopt_data;

static Bool ev_f(Index n, Number *x, Bool new_x, Number *obj, UserDataPtr ud) {
  ipopt_data *D = ud;
  if (D->minmax) {
    *obj = x[n - 1];
    return TRUE;
  }
  double s = 0, pw = D->p->criterion.power;
  for (int v = 0; v < D->nu; v++) s += pow(fabs(x[v]), pw);
  *obj = s;
  return TRUE;
}

static Bool ev_grad_f(Index n, Number *x, Bool new_x, Number *g, UserDataPtr ud) {
  ipopt_data *D = ud;
  memset(g, 0, sizeof(double) * (size_t)n);
  if (D->minmax) {
    g[n - 1] = 1;
    return TRUE;
  }
  double pw = D->p->criterion.power;
  for (int v = 0; v < D->nu; v++) g[v] = pw * pow(fabs(x[v]), pw - 1);
  return TRUE;
}

static Bool ev_g(Index n, Number *x, Bool new_x, Index m, Number *g, UserDataPtr ud) {
  ipopt_data *D = ud;
  const solver_problem *p = D->p;
  memset(g, 0, sizeof(double) * (size_t)m);
  int ncol = D->minmax ? n - 1 : n;
  for (int v = 0; v < ncol; v++) {
    int i = D->var_col[v];
    for (int k = p->col_start[i]; k < p->col_start[i + 1]; k++)
      g[p->row[k]] += D->rscale[p->row[k]] * D->scale[v] * p->val[k] * x[v];
  }
  if (D->minmax)
    for (int v = 0; v < D->nu; v++) g[p->m + v] = x[v] - x[n - 1];
  return TRUE;
}

static Bool ev_jac_g(Index n, Number *x, Bool new_x, Index m, Index nele, Index *iRow, Index *jCol, Number *values,
                     UserDataPtr ud) {
  ipopt_data *D = ud;
  const solver_problem *p = D->p;
  int ncol = D->minmax ? n - 1 : n, e = 0;
  for (int v = 0; v < ncol; v++) {
    int i = D->var_col[v];
    for (int k = p->col_start[i]; k < p->col_start[i + 1]; k++, e++) {
      if (values) values[e] = D->rscale[p->row[k]] * D->scale[v] * p->val[k];
      else {
        iRow[e] = p->row[k];
        jCol[e] = v;
      }
    }
  }
  if (D->minmax)
    for (int v = 0; v < D->nu; v++, e += 2) {
      if (values) {
        values[e] = 1;
        values[e + 1] = -1;
      } else {
        iRow[e] = iRow[e + 1] = p->m + v;
        jCol[e] = v;
        jCol[e + 1] = n - 1;
      }
    }
  return TRUE;
}

static Bool ev_h(Index n, Number *x, Bool new_x, Number obj_factor, Index m, Number *lambda, Bool new_lambda,
                 Index nele, Index *iRow, Index *jCol, Number *values, UserDataPtr ud) {
  ipopt_data *D = ud;
  if (D->minmax) return TRUE;
  double pw = D->p->criterion.power;
  for (int v = 0; v < D->nu; v++) {
    if (values) values[v] = obj_factor * pw * (pw - 1) * pow(fabs(x[v]), pw - 2);
    else iRow[v] = jCol[v] = v;
  }
  return TRUE;
}

static Bool ev_iter(Index alg_mod, Index iter_count, Number obj_value, Number inf_pr, Number inf_du, Number mu,
                    Number d_norm, Number regularization_size, Number alpha_du, Number alpha_pr, Index ls_trials,
                    UserDataPtr ud) {
  ((ipopt_data *)ud)->iterations = iter_count;
  return TRUE;
}

hexi_status solver_ipopt_solve(const solver_problem *p, const solver_options *opt, solver_workspace *ws,
                               solver_result *res, hexi_error *err) {
  ipopt_data D = {p, ws->rscale, 0, 0, p->criterion.type == SOLVER_MINMAX, NULL, NULL, 0, 0};
  hexi_status st = HEXI_OK;
  IpoptProblem ip = NULL;
  double *xl = NULL, *xu = NULL, *gl = NULL, *gu = NULL, *x = NULL, *mult = NULL;
  solver_row_scales(p, ws->rscale); /* as in the fast path */
  D.var_col = malloc(sizeof(int) * ((size_t)p->n + 1));
  D.scale = malloc(sizeof(double) * ((size_t)p->n + 1));
  if (!D.var_col || !D.scale) goto oom;
  for (int pass = 0; pass < 2; pass++)
    for (int i = 0; i < p->n; i++) {
      int empty = p->col_start[i + 1] == p->col_start[i];
      if (pass == 0 && p->kind[i] == SOLVER_UNILATERAL && p->strength[i] > 0) {
        D.var_col[D.nvar] = i;
        D.scale[D.nvar++] = p->strength[i];
        D.nnz += p->col_start[i + 1] - p->col_start[i];
      } else if (pass == 1 && p->kind[i] == SOLVER_FREE && !empty) {
        D.var_col[D.nvar] = i;
        D.scale[D.nvar++] = 1.0;
        D.nnz += p->col_start[i + 1] - p->col_start[i];
      }
      if (pass == 0) D.nu = D.nvar;
    }
  int nvar = D.nvar + D.minmax, ncon = p->m + (D.minmax ? D.nu : 0);
  int nele_jac = D.nnz + (D.minmax ? 2 * D.nu : 0), nele_hess = D.minmax ? 0 : D.nu;
  xl = malloc(sizeof(double) * (size_t)(nvar + 1));
  xu = malloc(sizeof(double) * (size_t)(nvar + 1));
  x = malloc(sizeof(double) * (size_t)(nvar + 1));
  gl = malloc(sizeof(double) * (size_t)(ncon + 1));
  gu = malloc(sizeof(double) * (size_t)(ncon + 1));
  mult = calloc((size_t)ncon + 1, sizeof(double));
  if (!xl || !xu || !x || !gl || !gu || !mult) goto oom;
  for (int v = 0; v < D.nvar; v++) {
    int i = D.var_col[v];
    if (v < D.nu) {
      xl[v] = 0;
      xu[v] = isfinite(p->upper[i]) ? p->upper[i] : IPOPT_INF;
      x[v] = fmin(IPOPT_START_ACT, 0.5 * p->upper[i]);
    } else {
      xl[v] = -IPOPT_INF;
      xu[v] = IPOPT_INF;
      x[v] = 0;
    }
  }
  if (D.minmax) {
    xl[nvar - 1] = 0;
    xu[nvar - 1] = IPOPT_INF;
    x[nvar - 1] = 2 * IPOPT_START_ACT;
  }
  for (int j = 0; j < p->m; j++) gl[j] = gu[j] = ws->rscale[j] * p->d[j];
  for (int r = p->m; r < ncon; r++) {
    gl[r] = -IPOPT_INF;
    gu[r] = 0;
  }
  ip = CreateIpoptProblem(nvar, xl, xu, ncon, gl, gu, nele_jac, nele_hess, 0, ev_f, ev_g, ev_grad_f, ev_jac_g, ev_h);
  if (!ip) goto oom;
  double tol = D.minmax ? IPOPT_TOL_MINMAX : IPOPT_TOL;
  AddIpoptIntOption(ip, "print_level", 0);
  AddIpoptStrOption(ip, "sb", "yes");
  AddIpoptNumOption(ip, "tol", tol);
  AddIpoptNumOption(ip, "constr_viol_tol", tol);
  AddIpoptNumOption(ip, "dual_inf_tol", tol);
  AddIpoptNumOption(ip, "compl_inf_tol", tol);
  AddIpoptNumOption(ip, "acceptable_tol", IPOPT_ACCEPTABLE_TOL);
  AddIpoptNumOption(ip, "bound_relax_factor", 0.0);
  AddIpoptNumOption(ip, "mu_min", IPOPT_MU_MIN);
  AddIpoptIntOption(ip, "max_iter", opt->max_iter > IPOPT_MIN_ITER ? opt->max_iter : IPOPT_MIN_ITER);
  AddIpoptStrOption(ip, "mu_strategy", "adaptive");
  if (D.minmax) {
    AddIpoptStrOption(ip, "jac_c_constant", "yes");
    AddIpoptStrOption(ip, "jac_d_constant", "yes");
    AddIpoptStrOption(ip, "hessian_constant", "yes");
  } else {
    AddIpoptStrOption(ip, "jac_c_constant", "yes");
  }
  SetIntermediateCallback(ip, ev_iter);
  double obj = 0;
  enum ApplicationReturnStatus rs = IpoptSolve(ip, x, NULL, &obj, mult, NULL, NULL, &D);
  res->iterations = D.iterations;
  for (int i = 0; i < p->n; i++) ws->f[i] = 0;
  for (int v = 0; v < D.nvar; v++) {
    double val = x[v] * D.scale[v];
    if (v < D.nu && val < 0) val = 0;
    ws->f[D.var_col[v]] = val;
  }
  for (int j = 0; j < p->m; j++) ws->lambda[j] = -mult[j] * ws->rscale[j];
  double kkt_obj, kkt_p, kkt_s, kkt_c;
  solver_kkt(p, ws->f, ws->lambda, &kkt_obj, &kkt_p, &kkt_s, &kkt_c);
  int kkt_met = kkt_p <= IPOPT_ACCEPT_KKT && kkt_s <= IPOPT_ACCEPT_KKT && kkt_c <= IPOPT_ACCEPT_KKT;
  if (rs == Solve_Succeeded || rs == Solved_To_Acceptable_Level || kkt_met) {
    /* tol is set beyond what double precision always reaches: Ipopt may stop short of it
     * (search direction too small, restoration) at a point that meets the KKT conditions */
    res->status = kkt_met || rs == Solve_Succeeded ? SOLVER_OPTIMAL : SOLVER_MAX_ITER;
  } else if (rs == Maximum_Iterations_Exceeded || rs == Infeasible_Problem_Detected || rs == Diverging_Iterates ||
             rs == Restoration_Failed || rs == Search_Direction_Becomes_Too_Small) {
    int feasible = 1;
    st = solver_lp_phase1(p, ws, res, &feasible, err);
    res->status = feasible ? SOLVER_MAX_ITER : SOLVER_INFEASIBLE;
  } else {
    st = hexi_fail(err, HEXI_ECOMPUTE, "Ipopt failed with return status %d", (int)rs);
  }
  goto done;
oom:
  st = hexi_fail(err, HEXI_ECOMPUTE, "out of memory setting up Ipopt for %d unknowns", p->n);
done:
  if (ip) FreeIpoptProblem(ip);
  free(xl);
  free(xu);
  free(x);
  free(gl);
  free(gu);
  free(mult);
  free(D.var_col);
  free(D.scale);
  return st;
}
